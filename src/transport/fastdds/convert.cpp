#include "convert.hpp"

#include <fbsched/msg/messages.hpp>

#include "fbsched_msg.h"
#include "fbsched_msgPubSubTypes.h"

#include <string>

namespace fbsched::transport::fastdds {
namespace {

namespace d = fbsched::msg;
namespace w = fbsched_fastdds::msg;  // the renamed IDL module, see rename_idl_module.cmake

static_assert(d::kMaxTasks == w::MAX_TASKS && d::kMaxState == w::MAX_STATE &&
                  d::kMaxSignals == w::MAX_SIGNALS && d::kMaxName == w::MAX_NAME &&
                  d::kMaxText == w::MAX_TEXT,
              "messages.hpp bounds differ from idl/fbsched_msg.idl");

template <std::size_t N>
std::string str(const eprosima::fastrtps::fixed_string<N>& s) {
  return std::string(s.c_str(), s.size());
}

// ---- domain -> wire (bounds already validated) ----
void to(const d::PlantSampleRequest& s, w::PlantSampleRequest& o) {
  o.executor_id(s.executor_id);
  o.loop_id(s.loop_id);
  o.seq(s.seq);
  o.virtual_time(s.virtual_time);
  o.actuation_seq(s.actuation_seq);
}
void to(const d::PlantOutput& s, w::PlantOutput& o) {
  o.executor_id(s.executor_id);
  o.loop_id(s.loop_id);
  o.request_seq(s.request_seq);
  o.virtual_time(s.virtual_time);
  o.state() = s.state;
  o.output() = s.output;
  o.wall_ns(s.wall_ns);
}
void to(const d::ActuatorCommand& s, w::ActuatorCommand& o) {
  o.executor_id(s.executor_id);
  o.loop_id(s.loop_id);
  o.seq(s.seq);
  o.virtual_time(s.virtual_time);
  o.u() = s.u;
  o.wall_ns(s.wall_ns);
}
void to(const d::UtilisationReport& s, w::UtilisationReport& o) {
  o.executor_id(s.executor_id);
  o.seq(s.seq);
  o.virtual_time(s.virtual_time);
  o.measured_utilisation(s.measured_utilisation);
  o.periods() = s.periods;
  o.wall_ns(s.wall_ns);
}
void to(const d::PeriodCommand& s, w::PeriodCommand& o) {
  o.executor_id(s.executor_id);
  o.seq(s.seq);
  o.periods() = s.periods;
  o.eta(s.eta);
  o.report_wall_ns(s.report_wall_ns);
  o.wall_ns(s.wall_ns);
  o.policy() = s.policy;
}
void to(const d::TrueExecutionTimes& s, w::TrueExecutionTimes& o) {
  o.executor_id(s.executor_id);
  o.seq(s.seq);
  o.virtual_time(s.virtual_time);
  o.execution_times() = s.execution_times;
  o.others_utilisation(s.others_utilisation);
}
void to(const d::JobStatistics& s, w::JobStatistics& o) {
  o.executor_id(s.executor_id);
  o.seq(s.seq);
  o.virtual_time(s.virtual_time);
  o.tasks().resize(s.tasks.size());
  for (std::size_t i = 0; i < s.tasks.size(); ++i) {
    const auto& t = s.tasks[i];
    auto& u = o.tasks()[i];
    u.task_id(t.task_id);
    u.name() = t.name;
    u.released(t.released);
    u.completed(t.completed);
    u.missed(t.missed);
  }
  o.busy_fraction(s.busy_fraction);
}
void to(const d::ComponentStatus& s, w::ComponentStatus& o) {
  o.component_id() = s.component_id;
  o.kind(static_cast<w::ComponentKind>(s.kind));
  o.state(static_cast<w::ComponentState>(s.state));
  o.virtual_time(s.virtual_time);
  o.wall_ns(s.wall_ns);
  o.message() = s.message;
}
void to(const d::Heartbeat& s, w::Heartbeat& o) {
  o.component_id() = s.component_id;
  o.kind(static_cast<w::ComponentKind>(s.kind));
  o.count(s.count);
  o.virtual_time(s.virtual_time);
  o.wall_ns(s.wall_ns);
}
void to(const d::TimeControl& s, w::TimeControl& o) {
  o.executor_id(s.executor_id);
  o.kind(static_cast<w::TimeControlKind>(s.kind));
  o.seq(s.seq);
  o.virtual_time(s.virtual_time);
  o.horizon(s.horizon);
  o.run_id() = s.run_id;
  o.wall_ns(s.wall_ns);
  o.message() = s.message;
  o.invocations(s.invocations);
  o.job_events(s.job_events);
  o.rejected_commands(s.rejected_commands);
  o.foreign_commands(s.foreign_commands);
}
void to(const d::InvocationRecord& s, w::InvocationRecord& o) {
  o.executor_id(s.executor_id);
  o.seq(s.seq);
  o.t_ns(s.t_ns);
  o.measured_utilisation(s.measured_utilisation);
  o.actual_utilisation(s.actual_utilisation);
  o.outcome(s.outcome);
  o.periods() = s.periods;
  o.applied_ns(s.applied_ns);
}
void to(const d::PlantTrace& s, w::PlantTrace& o) {
  o.executor_id(s.executor_id);
  o.loop_id(s.loop_id);
  o.first(s.first);
  o.grid_period(s.grid_period);
  o.outputs() = s.outputs;
}
void to(const d::JobEventBatch& s, w::JobEventBatch& o) {
  o.executor_id(s.executor_id);
  o.seq(s.seq);
  o.events().resize(s.events.size());
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    auto& e = o.events()[i];
    e.t_ns(s.events[i].t_ns);
    e.task(s.events[i].task);
    e.job(s.events[i].job);
    e.kind(s.events[i].kind);
  }
}

// ---- wire -> domain (validated afterwards) ----
void from(const w::PlantSampleRequest& s, d::PlantSampleRequest& o) {
  o.executor_id = s.executor_id();
  o.loop_id = s.loop_id();
  o.seq = s.seq();
  o.virtual_time = s.virtual_time();
  o.actuation_seq = s.actuation_seq();
}
void from(const w::PlantOutput& s, d::PlantOutput& o) {
  o.executor_id = s.executor_id();
  o.loop_id = s.loop_id();
  o.request_seq = s.request_seq();
  o.virtual_time = s.virtual_time();
  o.state = s.state();
  o.output = s.output();
  o.wall_ns = s.wall_ns();
}
void from(const w::ActuatorCommand& s, d::ActuatorCommand& o) {
  o.executor_id = s.executor_id();
  o.loop_id = s.loop_id();
  o.seq = s.seq();
  o.virtual_time = s.virtual_time();
  o.u = s.u();
  o.wall_ns = s.wall_ns();
}
void from(const w::UtilisationReport& s, d::UtilisationReport& o) {
  o.executor_id = s.executor_id();
  o.seq = s.seq();
  o.virtual_time = s.virtual_time();
  o.measured_utilisation = s.measured_utilisation();
  o.periods = s.periods();
  o.wall_ns = s.wall_ns();
}
void from(const w::PeriodCommand& s, d::PeriodCommand& o) {
  o.executor_id = s.executor_id();
  o.seq = s.seq();
  o.periods = s.periods();
  o.eta = s.eta();
  o.report_wall_ns = s.report_wall_ns();
  o.wall_ns = s.wall_ns();
  o.policy = str(s.policy());
}
void from(const w::TrueExecutionTimes& s, d::TrueExecutionTimes& o) {
  o.executor_id = s.executor_id();
  o.seq = s.seq();
  o.virtual_time = s.virtual_time();
  o.execution_times = s.execution_times();
  o.others_utilisation = s.others_utilisation();
}
void from(const w::JobStatistics& s, d::JobStatistics& o) {
  o.executor_id = s.executor_id();
  o.seq = s.seq();
  o.virtual_time = s.virtual_time();
  o.tasks.resize(s.tasks().size());
  for (std::size_t i = 0; i < s.tasks().size(); ++i) {
    const auto& t = s.tasks()[i];
    auto& u = o.tasks[i];
    u.task_id = t.task_id();
    u.name = str(t.name());
    u.released = t.released();
    u.completed = t.completed();
    u.missed = t.missed();
  }
  o.busy_fraction = s.busy_fraction();
}
void from(const w::ComponentStatus& s, d::ComponentStatus& o) {
  o.component_id = str(s.component_id());
  o.kind = static_cast<d::ComponentKind>(s.kind());
  o.state = static_cast<d::ComponentState>(s.state());
  o.virtual_time = s.virtual_time();
  o.wall_ns = s.wall_ns();
  o.message = str(s.message());
}
void from(const w::Heartbeat& s, d::Heartbeat& o) {
  o.component_id = str(s.component_id());
  o.kind = static_cast<d::ComponentKind>(s.kind());
  o.count = s.count();
  o.virtual_time = s.virtual_time();
  o.wall_ns = s.wall_ns();
}
void from(const w::TimeControl& s, d::TimeControl& o) {
  o.executor_id = s.executor_id();
  o.kind = static_cast<d::TimeControlKind>(s.kind());
  o.seq = s.seq();
  o.virtual_time = s.virtual_time();
  o.horizon = s.horizon();
  o.run_id = str(s.run_id());
  o.wall_ns = s.wall_ns();
  o.message = str(s.message());
  o.invocations = s.invocations();
  o.job_events = s.job_events();
  o.rejected_commands = s.rejected_commands();
  o.foreign_commands = s.foreign_commands();
}
void from(const w::InvocationRecord& s, d::InvocationRecord& o) {
  o.executor_id = s.executor_id();
  o.seq = s.seq();
  o.t_ns = s.t_ns();
  o.measured_utilisation = s.measured_utilisation();
  o.actual_utilisation = s.actual_utilisation();
  o.outcome = s.outcome();
  o.periods = s.periods();
  o.applied_ns = s.applied_ns();
}
void from(const w::PlantTrace& s, d::PlantTrace& o) {
  o.executor_id = s.executor_id();
  o.loop_id = s.loop_id();
  o.first = s.first();
  o.grid_period = s.grid_period();
  o.outputs = s.outputs();
}
void from(const w::JobEventBatch& s, d::JobEventBatch& o) {
  o.executor_id = s.executor_id();
  o.seq = s.seq();
  o.events.resize(s.events().size());
  for (std::size_t i = 0; i < s.events().size(); ++i) {
    const auto& e = s.events()[i];
    o.events[i] = {e.t_ns(), e.task(), e.job(), e.kind()};
  }
}

template <class D, class W, class PubSub>
TypeOps ops() {
  return TypeOps{
      []() -> eprosima::fastdds::dds::TopicDataType* { return new PubSub(); },
      [](const void* dom, void* wire) { to(*static_cast<const D*>(dom), *static_cast<W*>(wire)); },
      [](const void* wire, void* dom) { from(*static_cast<const W*>(wire), *static_cast<D*>(dom)); }};
}

}  // namespace

const TypeOps& type_ops(TypeId id) {
  static const TypeOps table[] = {
      ops<d::PlantSampleRequest, w::PlantSampleRequest, w::PlantSampleRequestPubSubType>(),
      ops<d::PlantOutput, w::PlantOutput, w::PlantOutputPubSubType>(),
      ops<d::ActuatorCommand, w::ActuatorCommand, w::ActuatorCommandPubSubType>(),
      ops<d::UtilisationReport, w::UtilisationReport, w::UtilisationReportPubSubType>(),
      ops<d::PeriodCommand, w::PeriodCommand, w::PeriodCommandPubSubType>(),
      ops<d::TrueExecutionTimes, w::TrueExecutionTimes, w::TrueExecutionTimesPubSubType>(),
      ops<d::JobStatistics, w::JobStatistics, w::JobStatisticsPubSubType>(),
      ops<d::ComponentStatus, w::ComponentStatus, w::ComponentStatusPubSubType>(),
      ops<d::Heartbeat, w::Heartbeat, w::HeartbeatPubSubType>(),
      ops<d::TimeControl, w::TimeControl, w::TimeControlPubSubType>(),
      ops<d::InvocationRecord, w::InvocationRecord, w::InvocationRecordPubSubType>(),
      ops<d::JobEventBatch, w::JobEventBatch, w::JobEventBatchPubSubType>(),
      ops<d::PlantTrace, w::PlantTrace, w::PlantTracePubSubType>(),
  };
  // The table follows TypeId's order.
  static_assert(static_cast<int>(TypeId::plant_trace) == 12);
  return table[static_cast<std::size_t>(id)];
}

}  // namespace fbsched::transport::fastdds
