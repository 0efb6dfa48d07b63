// SPDX-License-Identifier: Apache-2.0
#pragma once
// Domain struct <-> Cyclone DDS generated C struct, per TypeId. Bounds are
// checked by detail::validate before to_wire and after from_wire.

#include <dds/dds.h>

#include <cstddef>
#include <fbsched/transport/topics.hpp>
#include <vector>

namespace fbsched::transport::cyclonedds {

/// Element arrays for the sequences of structs of one sample on its way to
/// the wire; reused per writer, so steady writing does not allocate.
class Scratch {
 public:
  /// Zeroed storage for `bytes`, valid until the next begin().
  void* take(std::size_t bytes) {
    if (used_ == buffers_.size()) buffers_.emplace_back();
    auto& b = buffers_[used_++];
    b.assign((bytes + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t), std::max_align_t{});
    return b.data();
  }
  void begin() { used_ = 0; }

 private:
  std::vector<std::vector<std::max_align_t>> buffers_;
  std::size_t used_ = 0;
};

struct TypeOps {
  const dds_topic_descriptor_t* descriptor;
  /// `wire` is a zeroed struct of descriptor->m_size bytes. Sequences are
  /// pointed at the domain struct's storage or at `scratch` (not copied, not
  /// owned): valid until either changes.
  void (*to_wire)(const void* domain, void* wire, Scratch& scratch);
  void (*from_wire)(const void* wire, void* domain);
};

const TypeOps& type_ops(TypeId id);

}  // namespace fbsched::transport::cyclonedds
