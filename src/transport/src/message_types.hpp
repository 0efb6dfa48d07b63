// SPDX-License-Identifier: Apache-2.0
#pragma once
// Per-TypeId tables built from the message table, so that the bound checks
// and each backend's type support are not one hand-written switch each.

#include <array>
#include <cstddef>
#include <fbsched/msg/reflect.hpp>
#include <fbsched/transport/topics.hpp>
#include <type_traits>

namespace fbsched::transport::detail {

inline constexpr std::size_t kTypeCount = static_cast<std::size_t>(TypeId::plant_trace) + 1;

/// Calls f(std::type_identity<T>{}) for every struct of the table that is a topic type.
template <class F>
void for_each_message_type(F&& f) {
  msg::for_each_struct([&]<class T>(std::type_identity<T> t) {
    if constexpr (Message<T>) f(t);
  });
}

// Every TypeId has exactly one struct of the table.
static_assert([] {
  std::array<int, kTypeCount> seen{};
  bool ok = true;
  std::size_t n = 0;
  msg::for_each_struct([&]<class T>(std::type_identity<T>) {
    if constexpr (Message<T>) {
      const auto i = static_cast<std::size_t>(TopicType<T>::type_id);
      ok = ok && i < kTypeCount && seen[i]++ == 0;
      ++n;
    }
  });
  return ok && n == kTypeCount;
}());

/// An array indexed by TypeId: entry i is make.template operator()<T>() for
/// the T whose TypeId is i.
template <class Entry, class Make>
std::array<Entry, kTypeCount> by_type_id(Make make) {
  std::array<Entry, kTypeCount> table{};
  for_each_message_type([&]<class T>(std::type_identity<T>) {
    table[static_cast<std::size_t>(TopicType<T>::type_id)] = make.template operator()<T>();
  });
  return table;
}

/// Entry `type` of the table by_type_id<Entry>(Make{}), made on first use.
template <class Entry, class Make>
const Entry& table_entry(TypeId type) {
  static const auto table = by_type_id<Entry>(Make{});
  return table[static_cast<std::size_t>(type)];
}

}  // namespace fbsched::transport::detail
