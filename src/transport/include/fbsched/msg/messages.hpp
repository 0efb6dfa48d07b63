// SPDX-License-Identifier: Apache-2.0
#pragma once
// fbsched's messages as plain C++ structs: what components exchange, with no
// DDS type anywhere. Each struct, field, default, constant and enum is
// written once, in message_table.hpp (read it for the fields and what they
// mean); this header only expands the table. The transport backends convert
// at the edge and reject values over the IDL bounds, from the same table.

#include <cstddef>
#include <cstdint>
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

// clang-format off
#define FBSCHED_MSG_DECLARE_FIELD(role, type, name, bound, init) type name = init;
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
