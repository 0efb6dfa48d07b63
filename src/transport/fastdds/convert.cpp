// SPDX-License-Identifier: Apache-2.0
#include "convert.hpp"

#include <fbsched/msg/reflect.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "fbsched_msg.h"
#include "fbsched_msgPubSubTypes.h"
#include "message_types.hpp"
#include "wire_binding.hpp"

namespace fbsched::transport::fastdds {
namespace {

// The table's bounds name fbsched::msg's constants unqualified; wire types
// are always written w::, so nothing is ambiguous.
using namespace fbsched::msg;
namespace d = fbsched::msg;
namespace w = fbsched_fastdds::msg;  // the renamed IDL module, see rename_idl_module.cmake

#define FBSCHED_FAST_CONSTANT(name, idl_name, value) \
  static_assert(d::name == w::idl_name, "message_table.hpp differs from the IDL: " #idl_name);
FBSCHED_MSG_CONSTANTS(FBSCHED_FAST_CONSTANT)
#undef FBSCHED_FAST_CONSTANT

template <class T>
struct Wire;  // domain struct -> its generated class and type support

// Fast DDS generates an accessor per field: op sees the domain member and the
// reference the accessor returns (a value for scalars of a const sample).
#define FBSCHED_FAST_FIELD(role, type, name, bound, init) \
  op(std::integral_constant<std::size_t, (bound)>{}, dom.name, wire.name());
#define FBSCHED_FAST_BIND(Name)                 \
  template <>                                   \
  struct Wire<d::Name> {                        \
    using type = w::Name;                       \
    using pubsub = w::Name##PubSubType;         \
    FBSCHED_WIRE_EACH(Name, FBSCHED_FAST_FIELD) \
  };
FBSCHED_MSG_STRUCTS(FBSCHED_FAST_BIND)
#undef FBSCHED_FAST_BIND
#undef FBSCHED_FAST_FIELD

// How fastddsgen spells a bounded string and a sequence.
struct Vendor {
  template <std::size_t Bound>
  using string_t = eprosima::fastrtps::fixed_string<Bound>;
  template <class Seq>
  using element_t = typename Seq::value_type;
};

// Bounds are validated before a write, so nothing here truncates.
struct ToWire {
  template <std::size_t Bound, class D, class W>
  void operator()(std::integral_constant<std::size_t, Bound>, const D& dom, W& wire) const {
    detail::check_field<Vendor, Bound, D, W>();
    if constexpr (is_struct_sequence_v<D>) {
      wire.resize(dom.size());
      detail::each_element<Wire<typename D::value_type>>(dom.data(), wire.data(), dom.size(),
                                                         *this);
    } else if constexpr (std::is_same_v<D, std::string>) {
      wire = dom;
    } else if constexpr (is_sequence_v<D>) {
      wire.assign(dom.begin(), dom.end());  // reuses the generated vector's capacity
    } else {
      wire = static_cast<W>(dom);  // a scalar, or an enum of the same values
    }
  }
};

// Received samples are validated afterwards: Fast DDS's vectors do not
// enforce IDL bounds.
struct FromWire {
  template <std::size_t Bound, class D, class W>
  void operator()(std::integral_constant<std::size_t, Bound>, D& dom, const W& wire) const {
    using Wv = std::remove_cvref_t<W>;
    detail::check_field<Vendor, Bound, D, Wv>();
    if constexpr (is_struct_sequence_v<D>) {
      dom.resize(wire.size());
      detail::each_element<Wire<typename D::value_type>>(dom.data(), wire.data(), wire.size(),
                                                         *this);
    } else if constexpr (std::is_same_v<D, std::string>) {
      dom.assign(wire.c_str(), wire.size());
    } else if constexpr (is_sequence_v<D>) {
      dom.assign(wire.begin(), wire.end());
    } else {
      dom = static_cast<D>(wire);
    }
  }
};

// The generated deserialize() catches only NotEnoughMemoryException; fastcdr
// throws BadParamException too (e.g. a non-zero first encapsulation byte), and
// that escaped a reader's take() and ended the process (found by
// tests/fuzz/cdr_fastdds_fuzz.cpp). A sample that cannot be decoded is dropped.
template <class PubSub>
class CheckedType : public PubSub {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSub::deserialize(payload, data);
    } catch (const std::exception&) {  // fastcdr's exceptions and std::bad_alloc
      return false;
    }
  }
};

struct MakeOps {
  template <class T>
  TypeOps operator()() const {
    using Bind = Wire<T>;
    return {[]() -> eprosima::fastdds::dds::TopicDataType* {
              return new CheckedType<typename Bind::pubsub>();
            },
            [](const void* dom, void* wire) { detail::to_wire<Bind, T>(dom, wire, ToWire{}); },
            [](const void* wire, void* dom) { detail::from_wire<Bind, T>(wire, dom, FromWire{}); }};
  }
};

}  // namespace

const TypeOps& type_ops(TypeId id) {
  return detail::table_entry<TypeOps, MakeOps>(id);
}

}  // namespace fbsched::transport::fastdds
