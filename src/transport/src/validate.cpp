#include "validate.hpp"

#include <string>
#include <vector>

namespace fbsched::transport::detail {
namespace {

using namespace fbsched::msg;

// Collects the first violation; checks stay cheap when everything is in bounds.
class Checker {
 public:
  explicit Checker(const char* type) : type_(type) {}

  template <class V>
  void sequence(const char* field, const V& v, std::size_t bound) {
    if (status_.ok() && v.size() > bound) {
      fail(Errc::bound_exceeded, field, "has " + std::to_string(v.size()) +
                                            " elements, IDL bound is " + std::to_string(bound));
    }
  }
  void string(const char* field, const std::string& s, std::size_t bound) {
    if (!status_.ok()) return;
    if (s.size() > bound) {
      fail(Errc::bound_exceeded, field,
           "is " + std::to_string(s.size()) + " bytes, IDL bound is " + std::to_string(bound));
    } else if (s.find('\0') != std::string::npos) {
      fail(Errc::bad_parameter, field, "contains a NUL byte, which IDL strings cannot carry");
    }
  }
  template <class E>
  void enumeration(const char* field, E value, E last) {
    if (status_.ok() && static_cast<std::uint32_t>(value) > static_cast<std::uint32_t>(last)) {
      fail(Errc::bad_parameter, field,
           "has value " + std::to_string(static_cast<std::uint32_t>(value)) + " outside the enum");
    }
  }
  Status done() { return std::move(status_); }

 private:
  void fail(Errc code, const char* field, const std::string& what) {
    status_ = Status(code, std::string(type_) + "." + field + " " + what);
  }
  const char* type_;
  Status status_;
};

Status check(const PlantSampleRequest&) { return {}; }
Status check(const PlantOutput& s) {
  Checker c("PlantOutput");
  c.sequence("state", s.state, kMaxState);
  c.sequence("output", s.output, kMaxSignals);
  return c.done();
}
Status check(const ActuatorCommand& s) {
  Checker c("ActuatorCommand");
  c.sequence("u", s.u, kMaxSignals);
  return c.done();
}
Status check(const UtilisationReport& s) {
  Checker c("UtilisationReport");
  c.sequence("periods", s.periods, kMaxTasks);
  return c.done();
}
Status check(const PeriodCommand& s) {
  Checker c("PeriodCommand");
  c.sequence("periods", s.periods, kMaxTasks);
  c.string("policy", s.policy, kMaxName);
  return c.done();
}
Status check(const TrueExecutionTimes& s) {
  Checker c("TrueExecutionTimes");
  c.sequence("execution_times", s.execution_times, kMaxTasks);
  return c.done();
}
Status check(const JobStatistics& s) {
  Checker c("JobStatistics");
  c.sequence("tasks", s.tasks, kMaxTasks);
  for (const auto& t : s.tasks) c.string("tasks[].name", t.name, kMaxName);
  return c.done();
}
Status check(const ComponentStatus& s) {
  Checker c("ComponentStatus");
  c.string("component_id", s.component_id, kMaxName);
  c.string("message", s.message, kMaxText);
  c.enumeration("kind", s.kind, ComponentKind::launcher);
  c.enumeration("state", s.state, ComponentState::failed);
  return c.done();
}
Status check(const Heartbeat& s) {
  Checker c("Heartbeat");
  c.string("component_id", s.component_id, kMaxName);
  c.enumeration("kind", s.kind, ComponentKind::launcher);
  return c.done();
}
Status check(const TimeControl& s) {
  Checker c("TimeControl");
  c.string("run_id", s.run_id, kMaxName);
  c.string("message", s.message, kMaxText);
  c.enumeration("kind", s.kind, TimeControlKind::run_abort);
  return c.done();
}

Status check(const InvocationRecord& s) {
  Checker c("InvocationRecord");
  c.sequence("periods", s.periods, kMaxTasks);
  return c.done();
}
Status check(const PlantTrace& s) {
  Checker c("PlantTrace");
  c.sequence("outputs", s.outputs, kMaxTrace);
  return c.done();
}
Status check(const JobEventBatch& s) {
  Checker c("JobEventBatch");
  c.sequence("events", s.events, kMaxJobEvents);
  return c.done();
}

template <class T>
Status as(const void* p) {
  return check(*static_cast<const T*>(p));
}

}  // namespace

Status validate(TypeId type, const void* sample) {
  switch (type) {
    case TypeId::plant_sample_request: return as<PlantSampleRequest>(sample);
    case TypeId::plant_output: return as<PlantOutput>(sample);
    case TypeId::actuator_command: return as<ActuatorCommand>(sample);
    case TypeId::utilisation_report: return as<UtilisationReport>(sample);
    case TypeId::period_command: return as<PeriodCommand>(sample);
    case TypeId::true_execution_times: return as<TrueExecutionTimes>(sample);
    case TypeId::job_statistics: return as<JobStatistics>(sample);
    case TypeId::component_status: return as<ComponentStatus>(sample);
    case TypeId::heartbeat: return as<Heartbeat>(sample);
    case TypeId::time_control: return as<TimeControl>(sample);
    case TypeId::invocation_record: return as<InvocationRecord>(sample);
    case TypeId::job_event_batch: return as<JobEventBatch>(sample);
    case TypeId::plant_trace: return as<PlantTrace>(sample);
  }
  return {Errc::bad_parameter, "unknown type id"};
}

}  // namespace fbsched::transport::detail
