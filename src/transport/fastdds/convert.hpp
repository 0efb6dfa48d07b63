// SPDX-License-Identifier: Apache-2.0
#pragma once
// Domain struct <-> Fast DDS generated type, per TypeId. Bounds are checked
// by detail::validate before to_wire and after from_wire.

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fbsched/transport/topics.hpp>

namespace fbsched::transport::fastdds {

struct TypeOps {
  /// A new type support; the caller owns it (TypeSupport takes it over).
  eprosima::fastdds::dds::TopicDataType* (*make_type)();
  void (*to_wire)(const void* domain, void* wire);
  void (*from_wire)(const void* wire, void* domain);
};

const TypeOps& type_ops(TypeId id);

}  // namespace fbsched::transport::fastdds
