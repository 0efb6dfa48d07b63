// SPDX-License-Identifier: Apache-2.0
#pragma once
// Field-by-field access to fbsched's messages, expanded from
// message_table.hpp: what the bound checks and tests walk instead of naming
// each message's fields again.

#include <array>
#include <cstddef>
#include <cstdint>
#include <fbsched/msg/messages.hpp>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace fbsched::msg {

/// What the table says about one field besides its C++ type.
struct FieldInfo {
  std::string_view name;
  std::size_t bound;  ///< IDL bound of a string or sequence; 0 otherwise
  bool key;           ///< an IDL @key
};

/// Specialised for every struct of the table: name, field_count and
/// each(sample, f), which calls f(FieldInfo, member) in IDL order.
template <class T>
struct Reflect;

template <class T>
concept Reflected = requires {
  Reflect<std::remove_cv_t<T>>::name;
};

/// Specialised for every enum of the table: name and enumerators, in order.
template <class E>
struct ReflectEnum;

/// Calls f(FieldInfo, member) for each field of `sample`, in IDL order; the
/// member is const when `sample` is.
template <Reflected T, class F>
void for_each_field(T& sample, F&& f) {
  Reflect<std::remove_cv_t<T>>::each(sample, f);
}

/// The field kinds beyond scalars and enums: an IDL sequence (of scalars or
/// of structs) and an IDL string.
template <class T>
inline constexpr bool is_sequence_v = false;
template <class T, class A>
inline constexpr bool is_sequence_v<std::vector<T, A>> = true;
template <class T, std::size_t N>
inline constexpr bool is_sequence_v<Bounded<T, N>> = true;
template <class T>
inline constexpr bool is_struct_sequence_v = false;
template <class T, class A>
inline constexpr bool is_struct_sequence_v<std::vector<T, A>> = Reflected<T>;
template <class T, std::size_t N>
inline constexpr bool is_struct_sequence_v<Bounded<T, N>> = Reflected<T>;
/// A field whose table row must give a bound.
template <class T>
inline constexpr bool is_bounded_v = is_sequence_v<T> || std::is_same_v<T, std::string>;

#define FBSCHED_MSG_IS_KEY_key true
#define FBSCHED_MSG_IS_KEY_data false

#define FBSCHED_MSG_REFLECT_ENUMERATOR(name) #name,
#define FBSCHED_MSG_REFLECT_ENUM(Name)                                   \
  template <>                                                            \
  struct ReflectEnum<Name> {                                             \
    static constexpr std::string_view name = #Name;                      \
    static constexpr auto enumerators = std::to_array<std::string_view>( \
        {FBSCHED_MSG_ENUM_##Name(FBSCHED_MSG_REFLECT_ENUMERATOR)});      \
  };
FBSCHED_MSG_ENUMS(FBSCHED_MSG_REFLECT_ENUM)
#undef FBSCHED_MSG_REFLECT_ENUM
#undef FBSCHED_MSG_REFLECT_ENUMERATOR

// Expands to `0 +1 +1 ...`; parentheses would turn it into a call `0 (+1)(+1)`.
#define FBSCHED_MSG_REFLECT_COUNT(role, type, name, bound, init) \
  +1  // NOLINT(bugprone-macro-parentheses)
#define FBSCHED_MSG_REFLECT_CHECK(role, type, name, bound, init) \
  static_assert(is_bounded_v<type> == ((bound) != 0),            \
                "message_table.hpp: a string or sequence needs a bound, nothing else has one");
#define FBSCHED_MSG_REFLECT_FIELD(role, type, name, bound, init) \
  f(FieldInfo{#name, bound, FBSCHED_MSG_IS_KEY_##role}, sample.name);
// clang-format off
#define FBSCHED_MSG_REFLECT_STRUCT(Name)                                          \
  template <>                                                                     \
  struct Reflect<Name> {                                                          \
    static constexpr std::string_view name = #Name;                               \
    static constexpr std::size_t field_count =                                    \
        0 FBSCHED_MSG_FIELDS_##Name(FBSCHED_MSG_REFLECT_COUNT);                   \
    FBSCHED_MSG_FIELDS_##Name(FBSCHED_MSG_REFLECT_CHECK)                          \
    template <class S, class F>                                                   \
    static void each(S& sample, F& f) {                                           \
      FBSCHED_MSG_FIELDS_##Name(FBSCHED_MSG_REFLECT_FIELD)                        \
    }                                                                             \
  };
// clang-format on
FBSCHED_MSG_STRUCTS(FBSCHED_MSG_REFLECT_STRUCT)
#undef FBSCHED_MSG_REFLECT_STRUCT
#undef FBSCHED_MSG_REFLECT_FIELD
#undef FBSCHED_MSG_REFLECT_CHECK
#undef FBSCHED_MSG_REFLECT_COUNT

/// Calls f(std::type_identity<T>{}) for every struct of the table, nested
/// ones included, in declaration order.
template <class F>
constexpr void for_each_struct(F&& f) {
#define FBSCHED_MSG_VISIT_STRUCT(Name) f(std::type_identity<Name>{});
  FBSCHED_MSG_STRUCTS(FBSCHED_MSG_VISIT_STRUCT)
#undef FBSCHED_MSG_VISIT_STRUCT
}

/// Calls f(std::type_identity<E>{}) for every enum of the table.
template <class F>
constexpr void for_each_enum(F&& f) {
#define FBSCHED_MSG_VISIT_ENUM(Name) f(std::type_identity<Name>{});
  FBSCHED_MSG_ENUMS(FBSCHED_MSG_VISIT_ENUM)
#undef FBSCHED_MSG_VISIT_ENUM
}

/// One IDL constant of the table.
struct ConstantInfo {
  std::string_view name;      ///< e.g. kMaxTasks
  std::string_view idl_name;  ///< e.g. MAX_TASKS
  std::size_t value;
};

inline constexpr std::array constants{
#define FBSCHED_MSG_LIST_CONSTANT(name, idl_name, value) ConstantInfo{#name, #idl_name, name},
    FBSCHED_MSG_CONSTANTS(FBSCHED_MSG_LIST_CONSTANT)
#undef FBSCHED_MSG_LIST_CONSTANT
};

}  // namespace fbsched::msg
