// SPDX-License-Identifier: Apache-2.0
#pragma once
// The fuzz targets' input format for raw wire samples, shared by both vendors
// so that one seed corpus serves both: byte 0 picks the TypeId (modulo the
// number of types), the rest is the serialized payload exactly as it arrives in
// a DATA submessage, its 4-byte encapsulation header (CDR_BE/CDR_LE) first.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <type_traits>

#include "message_types.hpp"  // src/transport/src
#include "validate.hpp"

namespace fbsched::fuzz {

using transport::TypeId;

inline TypeId type_of(std::uint8_t b) {
  return static_cast<TypeId>(b % transport::detail::kTypeCount);
}

/// Calls f(std::type_identity<T>{}) for the domain struct T of `id`.
template <class F>
void with_type(TypeId id, F&& f) {
  transport::detail::for_each_message_type([&]<class T>(std::type_identity<T> t) {
    if (transport::TopicType<T>::type_id == id) f(t);
  });
}

/// What a backend does with a sample it decoded: the IDL bound checks. A
/// sample that passes them must hold nothing a reader could not handle.
template <class T>
void check_decoded(const T& sample) {
  const auto status = transport::detail::validate(transport::TopicType<T>::type_id, &sample);
  (void)status;  // a sample over a bound is dropped by the backend: not a bug
}

}  // namespace fbsched::fuzz
