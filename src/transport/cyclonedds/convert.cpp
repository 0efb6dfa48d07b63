#include "convert.hpp"

#include <fbsched/msg/messages.hpp>

#include "fbsched_msg.h"

#include <cstring>
#include <string>

namespace fbsched::transport::cyclonedds {
namespace {

namespace d = fbsched::msg;

static_assert(d::kMaxTasks == fbsched_msg_MAX_TASKS && d::kMaxState == fbsched_msg_MAX_STATE &&
                  d::kMaxSignals == fbsched_msg_MAX_SIGNALS && d::kMaxName == fbsched_msg_MAX_NAME &&
                  d::kMaxText == fbsched_msg_MAX_TEXT && d::kMaxJobEvents == fbsched_msg_MAX_JOB_EVENTS &&
                  d::kMaxTrace == fbsched_msg_MAX_TRACE,
              "messages.hpp bounds differ from idl/fbsched_msg.idl");

// Cyclone only reads a sample passed to dds_write, so lending the vector's
// buffer (with _release = false) avoids a copy.
dds_sequence_double lend(const std::vector<double>& v) {
  dds_sequence_double s;
  s._maximum = static_cast<std::uint32_t>(v.size());
  s._length = static_cast<std::uint32_t>(v.size());
  s._buffer = const_cast<double*>(v.data());
  s._release = false;
  return s;
}

std::vector<double> copy(const dds_sequence_double& s) {
  if (s._length == 0 || s._buffer == nullptr) return {};
  return std::vector<double>(s._buffer, s._buffer + s._length);
}

template <std::size_t N>
void put(char (&dst)[N], const std::string& src) {
  // validate() guarantees src.size() < N.
  std::memcpy(dst, src.data(), src.size());
  dst[src.size()] = '\0';
}

template <std::size_t N>
std::string get(const char (&src)[N]) {
  return std::string(src, strnlen(src, N));
}

// ---- domain -> wire ----
void to(const d::PlantSampleRequest& s, fbsched_msg_PlantSampleRequest& o, Scratch&) {
  o.executor_id = s.executor_id;
  o.loop_id = s.loop_id;
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.actuation_seq = s.actuation_seq;
}
void to(const d::PlantOutput& s, fbsched_msg_PlantOutput& o, Scratch&) {
  o.executor_id = s.executor_id;
  o.loop_id = s.loop_id;
  o.request_seq = s.request_seq;
  o.virtual_time = s.virtual_time;
  o.state = lend(s.state);
  o.output = lend(s.output);
  o.wall_ns = s.wall_ns;
}
void to(const d::ActuatorCommand& s, fbsched_msg_ActuatorCommand& o, Scratch&) {
  o.executor_id = s.executor_id;
  o.loop_id = s.loop_id;
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.u = lend(s.u);
  o.wall_ns = s.wall_ns;
}
void to(const d::UtilisationReport& s, fbsched_msg_UtilisationReport& o, Scratch&) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.measured_utilisation = s.measured_utilisation;
  o.periods = lend(s.periods);
  o.wall_ns = s.wall_ns;
}
void to(const d::PeriodCommand& s, fbsched_msg_PeriodCommand& o, Scratch&) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.periods = lend(s.periods);
  o.eta = s.eta;
  o.report_wall_ns = s.report_wall_ns;
  o.wall_ns = s.wall_ns;
  put(o.policy, s.policy);
}
void to(const d::TrueExecutionTimes& s, fbsched_msg_TrueExecutionTimes& o, Scratch&) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.execution_times = lend(s.execution_times);
  o.others_utilisation = s.others_utilisation;
}
void to(const d::JobStatistics& s, fbsched_msg_JobStatistics& o, Scratch& scratch) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  scratch.tasks.assign(s.tasks.size() * sizeof(fbsched_msg_TaskStatistics), 0);
  auto* tasks = reinterpret_cast<fbsched_msg_TaskStatistics*>(scratch.tasks.data());
  for (std::size_t i = 0; i < s.tasks.size(); ++i) {
    tasks[i].task_id = s.tasks[i].task_id;
    put(tasks[i].name, s.tasks[i].name);
    tasks[i].released = s.tasks[i].released;
    tasks[i].completed = s.tasks[i].completed;
    tasks[i].missed = s.tasks[i].missed;
  }
  o.tasks._maximum = static_cast<std::uint32_t>(s.tasks.size());
  o.tasks._length = static_cast<std::uint32_t>(s.tasks.size());
  o.tasks._buffer = tasks;
  o.tasks._release = false;
  o.busy_fraction = s.busy_fraction;
}
void to(const d::ComponentStatus& s, fbsched_msg_ComponentStatus& o, Scratch&) {
  put(o.component_id, s.component_id);
  o.kind = static_cast<fbsched_msg_ComponentKind>(s.kind);
  o.state = static_cast<fbsched_msg_ComponentState>(s.state);
  o.virtual_time = s.virtual_time;
  o.wall_ns = s.wall_ns;
  put(o.message, s.message);
}
void to(const d::Heartbeat& s, fbsched_msg_Heartbeat& o, Scratch&) {
  put(o.component_id, s.component_id);
  o.kind = static_cast<fbsched_msg_ComponentKind>(s.kind);
  o.count = s.count;
  o.virtual_time = s.virtual_time;
  o.wall_ns = s.wall_ns;
}
void to(const d::TimeControl& s, fbsched_msg_TimeControl& o, Scratch&) {
  o.executor_id = s.executor_id;
  o.kind = static_cast<fbsched_msg_TimeControlKind>(s.kind);
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.horizon = s.horizon;
  put(o.run_id, s.run_id);
  o.wall_ns = s.wall_ns;
  put(o.message, s.message);
  o.invocations = s.invocations;
  o.job_events = s.job_events;
  o.rejected_commands = s.rejected_commands;
  o.foreign_commands = s.foreign_commands;
}
void to(const d::InvocationRecord& s, fbsched_msg_InvocationRecord& o, Scratch&) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.t_ns = s.t_ns;
  o.measured_utilisation = s.measured_utilisation;
  o.actual_utilisation = s.actual_utilisation;
  o.outcome = s.outcome;
  o.periods = lend(s.periods);
  o.applied_ns = s.applied_ns;
}
void to(const d::PlantTrace& s, fbsched_msg_PlantTrace& o, Scratch&) {
  o.executor_id = s.executor_id;
  o.loop_id = s.loop_id;
  o.first = s.first;
  o.grid_period = s.grid_period;
  o.outputs = lend(s.outputs);
}
void to(const d::JobEventBatch& s, fbsched_msg_JobEventBatch& o, Scratch& scratch) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  scratch.events.assign(s.events.size() * sizeof(fbsched_msg_JobEvent), 0);
  auto* events = reinterpret_cast<fbsched_msg_JobEvent*>(scratch.events.data());
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    events[i].t_ns = s.events[i].t_ns;
    events[i].task = s.events[i].task;
    events[i].job = s.events[i].job;
    events[i].kind = s.events[i].kind;
  }
  o.events._maximum = static_cast<std::uint32_t>(s.events.size());
  o.events._length = static_cast<std::uint32_t>(s.events.size());
  o.events._buffer = events;
  o.events._release = false;
}

// ---- wire -> domain ----
void from(const fbsched_msg_PlantSampleRequest& s, d::PlantSampleRequest& o) {
  o.executor_id = s.executor_id;
  o.loop_id = s.loop_id;
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.actuation_seq = s.actuation_seq;
}
void from(const fbsched_msg_PlantOutput& s, d::PlantOutput& o) {
  o.executor_id = s.executor_id;
  o.loop_id = s.loop_id;
  o.request_seq = s.request_seq;
  o.virtual_time = s.virtual_time;
  o.state = copy(s.state);
  o.output = copy(s.output);
  o.wall_ns = s.wall_ns;
}
void from(const fbsched_msg_ActuatorCommand& s, d::ActuatorCommand& o) {
  o.executor_id = s.executor_id;
  o.loop_id = s.loop_id;
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.u = copy(s.u);
  o.wall_ns = s.wall_ns;
}
void from(const fbsched_msg_UtilisationReport& s, d::UtilisationReport& o) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.measured_utilisation = s.measured_utilisation;
  o.periods = copy(s.periods);
  o.wall_ns = s.wall_ns;
}
void from(const fbsched_msg_PeriodCommand& s, d::PeriodCommand& o) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.periods = copy(s.periods);
  o.eta = s.eta;
  o.report_wall_ns = s.report_wall_ns;
  o.wall_ns = s.wall_ns;
  o.policy = get(s.policy);
}
void from(const fbsched_msg_TrueExecutionTimes& s, d::TrueExecutionTimes& o) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.execution_times = copy(s.execution_times);
  o.others_utilisation = s.others_utilisation;
}
void from(const fbsched_msg_JobStatistics& s, d::JobStatistics& o) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.tasks.resize(s.tasks._length);
  for (std::uint32_t i = 0; i < s.tasks._length; ++i) {
    const auto& t = s.tasks._buffer[i];
    o.tasks[i].task_id = t.task_id;
    o.tasks[i].name = get(t.name);
    o.tasks[i].released = t.released;
    o.tasks[i].completed = t.completed;
    o.tasks[i].missed = t.missed;
  }
  o.busy_fraction = s.busy_fraction;
}
void from(const fbsched_msg_ComponentStatus& s, d::ComponentStatus& o) {
  o.component_id = get(s.component_id);
  o.kind = static_cast<d::ComponentKind>(s.kind);
  o.state = static_cast<d::ComponentState>(s.state);
  o.virtual_time = s.virtual_time;
  o.wall_ns = s.wall_ns;
  o.message = get(s.message);
}
void from(const fbsched_msg_Heartbeat& s, d::Heartbeat& o) {
  o.component_id = get(s.component_id);
  o.kind = static_cast<d::ComponentKind>(s.kind);
  o.count = s.count;
  o.virtual_time = s.virtual_time;
  o.wall_ns = s.wall_ns;
}
void from(const fbsched_msg_TimeControl& s, d::TimeControl& o) {
  o.executor_id = s.executor_id;
  o.kind = static_cast<d::TimeControlKind>(s.kind);
  o.seq = s.seq;
  o.virtual_time = s.virtual_time;
  o.horizon = s.horizon;
  o.run_id = get(s.run_id);
  o.wall_ns = s.wall_ns;
  o.message = get(s.message);
  o.invocations = s.invocations;
  o.job_events = s.job_events;
  o.rejected_commands = s.rejected_commands;
  o.foreign_commands = s.foreign_commands;
}
void from(const fbsched_msg_InvocationRecord& s, d::InvocationRecord& o) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.t_ns = s.t_ns;
  o.measured_utilisation = s.measured_utilisation;
  o.actual_utilisation = s.actual_utilisation;
  o.outcome = s.outcome;
  o.periods = copy(s.periods);
  o.applied_ns = s.applied_ns;
}
void from(const fbsched_msg_PlantTrace& s, d::PlantTrace& o) {
  o.executor_id = s.executor_id;
  o.loop_id = s.loop_id;
  o.first = s.first;
  o.grid_period = s.grid_period;
  o.outputs = copy(s.outputs);
}
void from(const fbsched_msg_JobEventBatch& s, d::JobEventBatch& o) {
  o.executor_id = s.executor_id;
  o.seq = s.seq;
  o.events.resize(s.events._length);
  for (std::uint32_t i = 0; i < s.events._length; ++i) {
    const auto& e = s.events._buffer[i];
    o.events[i] = {e.t_ns, e.task, e.job, e.kind};
  }
}

template <class D, class W>
TypeOps ops(const dds_topic_descriptor_t& desc) {
  return TypeOps{
      &desc,
      [](const void* dom, void* wire, Scratch& s) {
        to(*static_cast<const D*>(dom), *static_cast<W*>(wire), s);
      },
      [](const void* wire, void* dom) { from(*static_cast<const W*>(wire), *static_cast<D*>(dom)); }};
}

}  // namespace

const TypeOps& type_ops(TypeId id) {
  static const TypeOps table[] = {
      ops<d::PlantSampleRequest, fbsched_msg_PlantSampleRequest>(fbsched_msg_PlantSampleRequest_desc),
      ops<d::PlantOutput, fbsched_msg_PlantOutput>(fbsched_msg_PlantOutput_desc),
      ops<d::ActuatorCommand, fbsched_msg_ActuatorCommand>(fbsched_msg_ActuatorCommand_desc),
      ops<d::UtilisationReport, fbsched_msg_UtilisationReport>(fbsched_msg_UtilisationReport_desc),
      ops<d::PeriodCommand, fbsched_msg_PeriodCommand>(fbsched_msg_PeriodCommand_desc),
      ops<d::TrueExecutionTimes, fbsched_msg_TrueExecutionTimes>(fbsched_msg_TrueExecutionTimes_desc),
      ops<d::JobStatistics, fbsched_msg_JobStatistics>(fbsched_msg_JobStatistics_desc),
      ops<d::ComponentStatus, fbsched_msg_ComponentStatus>(fbsched_msg_ComponentStatus_desc),
      ops<d::Heartbeat, fbsched_msg_Heartbeat>(fbsched_msg_Heartbeat_desc),
      ops<d::TimeControl, fbsched_msg_TimeControl>(fbsched_msg_TimeControl_desc),
      ops<d::InvocationRecord, fbsched_msg_InvocationRecord>(fbsched_msg_InvocationRecord_desc),
      ops<d::JobEventBatch, fbsched_msg_JobEventBatch>(fbsched_msg_JobEventBatch_desc),
      ops<d::PlantTrace, fbsched_msg_PlantTrace>(fbsched_msg_PlantTrace_desc),
  };
  static_assert(static_cast<int>(TypeId::plant_trace) == 12);  // table follows TypeId
  return table[static_cast<std::size_t>(id)];
}

}  // namespace fbsched::transport::cyclonedds
