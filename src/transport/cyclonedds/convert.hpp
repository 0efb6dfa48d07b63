#pragma once
// Domain struct <-> Cyclone DDS generated C struct, per TypeId. Bounds are
// checked by detail::validate before to_wire and after from_wire.

#include <fbsched/transport/topics.hpp>

#include <dds/dds.h>

#include <vector>

struct fbsched_msg_TaskStatistics;

namespace fbsched::transport::cyclonedds {

/// Temporary storage a conversion to the wire may need; reused per writer.
struct Scratch {
  std::vector<unsigned char> tasks;   // fbsched_msg_TaskStatistics[], raw storage
  std::vector<unsigned char> events;  // fbsched_msg_JobEvent[], raw storage
};

struct TypeOps {
  const dds_topic_descriptor_t* descriptor;
  /// `wire` is a struct of descriptor->m_size bytes. Sequences are pointed at
  /// the domain struct's storage (not copied, not owned): valid until the
  /// domain struct changes.
  void (*to_wire)(const void* domain, void* wire, Scratch& scratch);
  void (*from_wire)(const void* wire, void* domain);
};

const TypeOps& type_ops(TypeId id);

}  // namespace fbsched::transport::cyclonedds
