// SPDX-License-Identifier: Apache-2.0
#pragma once
// Status events of writers and readers, delivered from a middleware thread.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace fbsched::transport {

enum class EventKind {
  matched,             ///< a remote endpoint matched (current_count went up)
  unmatched,           ///< a remote endpoint went away (current_count went down)
  liveliness_lost,     ///< writer: it failed to assert liveliness in time
  liveliness_changed,  ///< reader: a matched writer became alive or not alive
  deadline_missed,     ///< an instance had no sample within the deadline
  incompatible_qos,    ///< a remote endpoint did not match because of `policy`
  sample_lost,         ///< reader: a sample was lost (best effort) or dropped
  sample_rejected      ///< reader: a sample was refused (e.g. over an IDL bound)
};

/// The QoS policy named in an incompatible_qos event.
enum class QosPolicy {
  none,
  reliability,
  durability,
  history,
  deadline,
  liveliness,
  lifespan,
  ownership,
  ownership_strength,
  destination_order,
  presentation,
  latency_budget,
  partition,
  resource_limits,
  durability_service,
  data_representation,
  type_consistency,
  other
};

[[nodiscard]] std::string_view to_string(EventKind kind) noexcept;
[[nodiscard]] std::string_view to_string(QosPolicy policy) noexcept;

struct StatusEvent {
  EventKind kind = EventKind::matched;
  std::string topic;
  bool writer_side = false;            ///< true: a writer's event, false: a reader's
  std::int32_t total_count = 0;        ///< cumulative count of this status
  std::int32_t current_count = 0;      ///< matched: remote endpoints now matched
  std::int32_t alive_count = 0;        ///< liveliness_changed: writers alive now
  std::int32_t not_alive_count = 0;    ///< liveliness_changed: writers not alive now
  QosPolicy policy = QosPolicy::none;  ///< incompatible_qos only
  std::string detail;                  ///< free text, e.g. a rejected sample's reason
};

/// Called on a middleware thread: must not block and must not destroy the
/// endpoint that raised the event.
using EventHandler = std::function<void(const StatusEvent&)>;

}  // namespace fbsched::transport
