// SPDX-License-Identifier: Apache-2.0
#pragma once
// fbsched's messages as plain C++ structs: what components exchange, with no
// DDS type anywhere. Each struct, field, default, constant and enum is
// written once, in message_table.hpp (read it for the fields and what they
// mean); this header only expands the table. The transport backends convert
// at the edge and reject values over the IDL bounds, from the same table.
//
// A sequence the table spells std::vector<T> with bound N is stored as
// msg::Bounded<T, N> (bounded.hpp): its elements live inside the message, so
// a message within its bounds owns no heap memory.

#include <cstddef>
#include <cstdint>
#include <fbsched/msg/bounded.hpp>
#include <fbsched/msg/message_table.hpp>
#include <string>
#include <vector>

namespace fbsched::msg {

#define FBSCHED_MSG_DECLARE_CONSTANT(name, idl_name, value) \
  inline constexpr std::size_t name = value;
FBSCHED_MSG_CONSTANTS(FBSCHED_MSG_DECLARE_CONSTANT)
#undef FBSCHED_MSG_DECLARE_CONSTANT

#define FBSCHED_MSG_DECLARE_ENUMERATOR(name) name,
#define FBSCHED_MSG_DECLARE_ENUM(Name) \
  enum class Name : std::uint32_t { FBSCHED_MSG_ENUM_##Name(FBSCHED_MSG_DECLARE_ENUMERATOR) };
FBSCHED_MSG_ENUMS(FBSCHED_MSG_DECLARE_ENUM)
#undef FBSCHED_MSG_DECLARE_ENUM
#undef FBSCHED_MSG_DECLARE_ENUMERATOR

namespace detail {
/// The member type of a table row: a bounded sequence is stored inline.
template <class T, std::size_t Bound>
struct Storage {
  using type = T;
};
template <class T, std::size_t Bound>
struct Storage<std::vector<T>, Bound> {
  using type = Bounded<T, Bound>;
};
}  // namespace detail

// clang-format off
#define FBSCHED_MSG_DECLARE_FIELD(role, field_type, name, bound, init) \
  typename detail::Storage<field_type, bound>::type name = init;
#define FBSCHED_MSG_DECLARE_STRUCT(Name)                 \
  struct Name {                                          \
    FBSCHED_MSG_FIELDS_##Name(FBSCHED_MSG_DECLARE_FIELD) \
    bool operator==(const Name&) const = default;        \
  };
// clang-format on
FBSCHED_MSG_STRUCTS(FBSCHED_MSG_DECLARE_STRUCT)
#undef FBSCHED_MSG_DECLARE_STRUCT
#undef FBSCHED_MSG_DECLARE_FIELD

}  // namespace fbsched::msg
