// SPDX-License-Identifier: Apache-2.0
#include "convert.hpp"

#include <algorithm>
#include <cstring>
#include <fbsched/msg/reflect.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "fbsched_msg.h"
#include "message_types.hpp"
#include "wire_binding.hpp"

namespace fbsched::transport::cyclonedds {
namespace {

// The table's bounds name fbsched::msg's constants unqualified; the C types
// all start with fbsched_msg_, so nothing is ambiguous.
using namespace fbsched::msg;
namespace d = fbsched::msg;

#define FBSCHED_CYCLONE_CONSTANT(name, idl_name, value) \
  static_assert(d::name == fbsched_msg_##idl_name,      \
                "message_table.hpp differs from the IDL: " #idl_name);
FBSCHED_MSG_CONSTANTS(FBSCHED_CYCLONE_CONSTANT)
#undef FBSCHED_CYCLONE_CONSTANT

template <class T>
struct Wire;  // domain struct -> its generated C struct and topic descriptor

// idlc generates a C struct per IDL struct, with members in IDL order: op
// sees the domain member and the C member. `layout` sums the C members as
// the table lists them, so that a field missing from the table changes the
// struct's size (checked below).
#define FBSCHED_CYCLONE_FIELD(role, type, name, bound, init) \
  op(std::integral_constant<std::size_t, (bound)>{}, dom.name, wire.name);
#define FBSCHED_CYCLONE_LAYOUT(role, type, name, bound, init) \
  add(sizeof(S::name), alignof(decltype(S::name)));
#define FBSCHED_CYCLONE_BIND(Name)                                                          \
  template <>                                                                               \
  struct Wire<d::Name> {                                                                    \
    using type = fbsched_msg_##Name;                                                        \
    static const dds_topic_descriptor_t& descriptor() { return fbsched_msg_##Name##_desc; } \
    FBSCHED_WIRE_EACH(Name, FBSCHED_CYCLONE_FIELD)                                          \
  };
FBSCHED_MSG_STRUCTS(FBSCHED_CYCLONE_BIND)
#undef FBSCHED_CYCLONE_BIND
#undef FBSCHED_CYCLONE_FIELD

// How idlc spells a bounded string and a sequence.
struct Vendor {
  template <std::size_t Bound>
  using string_t = char[Bound + 1];
  template <class Seq>
  using element_t = std::remove_pointer_t<decltype(Seq::_buffer)>;
};

// Bounds are validated before a write; the string copy still stops at the
// C array's end.
struct ToWire {
  Scratch& scratch;

  template <std::size_t Bound, class D, class W>
  void operator()(std::integral_constant<std::size_t, Bound>, const D& dom, W& wire) const {
    detail::check_field<Vendor, Bound, D, W>();
    if constexpr (std::is_same_v<D, std::string>) {
      const std::size_t n = std::min(dom.size(), Bound);
      std::memcpy(wire, dom.data(), n);
      wire[n] = '\0';
    } else if constexpr (is_sequence_v<D>) {
      // Cyclone only reads a sample passed to dds_write, so lending storage
      // (with _release = false) avoids a copy of scalar sequences.
      using E = Vendor::element_t<W>;
      E* buffer = nullptr;
      if constexpr (is_struct_sequence_v<D>) {
        buffer = static_cast<E*>(scratch.take(dom.size() * sizeof(E)));
        detail::each_element<Wire<typename D::value_type>>(dom.data(), buffer, dom.size(), *this);
      } else {
        buffer = const_cast<E*>(dom.data());
      }
      wire._maximum = static_cast<std::uint32_t>(dom.size());
      wire._length = static_cast<std::uint32_t>(dom.size());
      wire._buffer = buffer;
      wire._release = false;
    } else {
      wire = static_cast<W>(dom);  // a scalar, or an enum of the same values
    }
  }
};

struct FromWire {
  template <std::size_t Bound, class D, class W>
  void operator()(std::integral_constant<std::size_t, Bound>, D& dom, const W& wire) const {
    detail::check_field<Vendor, Bound, D, W>();
    if constexpr (std::is_same_v<D, std::string>) {
      dom.assign(wire, strnlen(wire, sizeof(W)));
    } else if constexpr (is_sequence_v<D>) {
      const std::uint32_t n = wire._buffer == nullptr ? 0 : wire._length;
      if constexpr (is_struct_sequence_v<D>) {
        dom.resize(n);
        detail::each_element<Wire<typename D::value_type>>(dom.data(), wire._buffer, n, *this);
      } else {
        dom.assign(wire._buffer, wire._buffer + n);
      }
    } else {
      dom = static_cast<D>(wire);
    }
  }
};

// Adds up a C struct the way the compiler lays it out.
struct Layout {
  std::size_t size = 0;
  std::size_t align = 1;
  constexpr void add(std::size_t member_size, std::size_t member_align) {
    size = (size + member_align - 1) / member_align * member_align + member_size;
    align = std::max(align, member_align);
  }
  constexpr std::size_t total() const { return (size + align - 1) / align * align; }
};

#define FBSCHED_CYCLONE_SIZE(Name)                                          \
  static_assert(                                                            \
      [] {                                                                  \
        using S = fbsched_msg_##Name;                                       \
        Layout l;                                                           \
        auto add = [&](std::size_t s, std::size_t a) { l.add(s, a); };      \
        FBSCHED_MSG_FIELDS_##Name(FBSCHED_CYCLONE_LAYOUT) return l.total(); \
      }() == sizeof(fbsched_msg_##Name),                                    \
      "fbsched_msg_" #Name " has fields message_table.hpp does not list");
FBSCHED_MSG_STRUCTS(FBSCHED_CYCLONE_SIZE)
#undef FBSCHED_CYCLONE_SIZE
#undef FBSCHED_CYCLONE_LAYOUT

struct MakeOps {
  template <class T>
  TypeOps operator()() const {
    using Bind = Wire<T>;
    return {&Bind::descriptor(),
            [](const void* dom, void* wire, Scratch& scratch) {
              scratch.begin();
              detail::to_wire<Bind, T>(dom, wire, ToWire{scratch});
            },
            [](const void* wire, void* dom) { detail::from_wire<Bind, T>(wire, dom, FromWire{}); }};
  }
};

}  // namespace

const TypeOps& type_ops(TypeId id) {
  return detail::table_entry<TypeOps, MakeOps>(id);
}

}  // namespace fbsched::transport::cyclonedds
