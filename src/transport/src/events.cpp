// SPDX-License-Identifier: Apache-2.0
#include <fbsched/transport/events.hpp>

namespace fbsched::transport {

std::string_view to_string(EventKind kind) noexcept {
  switch (kind) {
    case EventKind::matched:
      return "matched";
    case EventKind::unmatched:
      return "unmatched";
    case EventKind::liveliness_lost:
      return "liveliness_lost";
    case EventKind::liveliness_changed:
      return "liveliness_changed";
    case EventKind::deadline_missed:
      return "deadline_missed";
    case EventKind::incompatible_qos:
      return "incompatible_qos";
    case EventKind::sample_lost:
      return "sample_lost";
    case EventKind::sample_rejected:
      return "sample_rejected";
  }
  return "unknown";
}

std::string_view to_string(QosPolicy policy) noexcept {
  switch (policy) {
    case QosPolicy::none:
      return "none";
    case QosPolicy::reliability:
      return "reliability";
    case QosPolicy::durability:
      return "durability";
    case QosPolicy::history:
      return "history";
    case QosPolicy::deadline:
      return "deadline";
    case QosPolicy::liveliness:
      return "liveliness";
    case QosPolicy::lifespan:
      return "lifespan";
    case QosPolicy::ownership:
      return "ownership";
    case QosPolicy::ownership_strength:
      return "ownership_strength";
    case QosPolicy::destination_order:
      return "destination_order";
    case QosPolicy::presentation:
      return "presentation";
    case QosPolicy::latency_budget:
      return "latency_budget";
    case QosPolicy::partition:
      return "partition";
    case QosPolicy::resource_limits:
      return "resource_limits";
    case QosPolicy::durability_service:
      return "durability_service";
    case QosPolicy::data_representation:
      return "data_representation";
    case QosPolicy::type_consistency:
      return "type_consistency";
    case QosPolicy::other:
      return "other";
  }
  return "unknown";
}

}  // namespace fbsched::transport
