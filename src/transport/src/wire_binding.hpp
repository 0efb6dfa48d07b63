// SPDX-License-Identifier: Apache-2.0
#pragma once
// What both vendors' converters share: the check of a generated field type
// against its table row, and the type-erased entry points. Each vendor binds
// the table's field names to its generated types (Bind::each) and says how
// it spells a bounded string and a sequence's element (Vendor).

#include <cstddef>
#include <fbsched/msg/reflect.hpp>
#include <string>
#include <type_traits>

namespace fbsched::transport::detail {

// A mismatch fails to compile in the backend rather than converting silently.
template <class Vendor, std::size_t Bound, class D, class W>
constexpr void check_field() {
  if constexpr (std::is_same_v<D, std::string>) {
    static_assert(std::is_same_v<W, typename Vendor::template string_t<Bound>>,
                  "IDL string bound differs from message_table.hpp");
  } else if constexpr (std::is_enum_v<D>) {
    static_assert(std::is_enum_v<W> && sizeof(W) == sizeof(D),
                  "IDL enum differs from message_table.hpp");
  } else if constexpr (msg::is_struct_sequence_v<D>) {
    // Checked element by element, field by field.
  } else if constexpr (msg::is_sequence_v<D>) {
    static_assert(std::is_same_v<typename Vendor::template element_t<W>, typename D::value_type>,
                  "IDL sequence type differs from message_table.hpp");
  } else {
    static_assert(std::is_same_v<W, D>, "IDL field type differs from message_table.hpp");
  }
}

/// The body of a vendor's Wire<T>: each(dom, wire, op) calls
/// op(integral_constant<bound>, domain member, generated member) per field of
/// the table, with FIELD(role, type, name, bound, init) naming the generated
/// member as the vendor spells it.
#define FBSCHED_WIRE_EACH(Name, FIELD)              \
  template <class D, class W, class Op>             \
  static void each(D& dom, W& wire, const Op& op) { \
    FBSCHED_MSG_FIELDS_##Name(FIELD)                \
  }

/// Converts the n elements of a sequence of structs, each with Bind::each.
template <class Bind, class D, class W, class Op>
void each_element(D* dom, W* wire, std::size_t n, const Op& op) {
  for (std::size_t i = 0; i < n; ++i) Bind::each(dom[i], wire[i], op);
}

/// Domain sample `dom` of type T into the generated sample `wire`.
template <class Bind, class T, class Op>
void to_wire(const void* dom, void* wire, const Op& op) {
  Bind::each(*static_cast<const T*>(dom), *static_cast<typename Bind::type*>(wire), op);
}

/// Generated sample `wire` into the domain sample `dom` of type T.
template <class Bind, class T, class Op>
void from_wire(const void* wire, void* dom, const Op& op) {
  Bind::each(*static_cast<T*>(dom), *static_cast<const typename Bind::type*>(wire), op);
}

}  // namespace fbsched::transport::detail
