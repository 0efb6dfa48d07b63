#pragma once
// fbsched's messages as plain C++ structs: what components exchange, with no
// DDS type anywhere. They mirror idl/fbsched_msg.idl field for field; the
// transport backends convert at the edge and reject values over the bounds
// below (a static_assert in each backend keeps the two files in step).

#include <cstdint>
#include <string>
#include <vector>

namespace fbsched::msg {

inline constexpr std::size_t kMaxTasks = 16;   ///< tasks per executor
inline constexpr std::size_t kMaxState = 8;    ///< plant state dimension
inline constexpr std::size_t kMaxSignals = 4;  ///< plant outputs / actuator inputs
inline constexpr std::size_t kMaxName = 32;    ///< identifier length, bytes
inline constexpr std::size_t kMaxText = 256;   ///< message length, bytes
inline constexpr std::size_t kMaxJobEvents = 256;  ///< job-log entries per JobEventBatch
inline constexpr std::size_t kMaxTrace = 256;      ///< grid points per PlantTrace

/// Executor -> plant (lockstep): "give me loop `loop_id`'s output at `virtual_time`".
struct PlantSampleRequest {
  std::uint32_t executor_id = 0;  ///< key
  std::uint32_t loop_id = 0;      ///< key
  std::uint64_t seq = 0;          ///< per (executor, loop), from 1
  double virtual_time = 0.0;      ///< s
  /// The plant answers only after applying the ActuatorCommand with this seq
  /// (topics are not ordered with each other); 0 when none was sent yet.
  std::uint64_t actuation_seq = 0;
  bool operator==(const PlantSampleRequest&) const = default;
};

/// Plant -> executor: state and measurement of one loop.
struct PlantOutput {
  std::uint32_t executor_id = 0;  ///< key
  std::uint32_t loop_id = 0;      ///< key
  std::uint64_t request_seq = 0;  ///< lockstep: the seq answered; real time: 0
  double virtual_time = 0.0;      ///< s, the time the output refers to
  std::vector<double> state;      ///< x, at most kMaxState
  std::vector<double> output;     ///< y, at most kMaxSignals
  std::int64_t wall_ns = 0;       ///< sender's steady clock
  bool operator==(const PlantOutput&) const = default;
};

/// Executor -> plant: the control signal a job wrote at its completion.
struct ActuatorCommand {
  std::uint32_t executor_id = 0;  ///< key
  std::uint32_t loop_id = 0;      ///< key
  std::uint64_t seq = 0;          ///< job number of the control task, from 1
  double virtual_time = 0.0;      ///< s, when the actuation takes effect
  std::vector<double> u;          ///< at most kMaxSignals
  std::int64_t wall_ns = 0;
  bool operator==(const ActuatorCommand&) const = default;
};

/// Executor -> scheduler, once per FS invocation j.
struct UtilisationReport {
  std::uint32_t executor_id = 0;        ///< key
  std::uint64_t seq = 0;                ///< j, from 1
  double virtual_time = 0.0;            ///< s
  double measured_utilisation = 0.0;    ///< U-hat, clipped to [0, 1]
  std::vector<double> periods;          ///< current control periods, s; at most kMaxTasks
  std::int64_t wall_ns = 0;             ///< sender's clock, echoed in PeriodCommand
  bool operator==(const UtilisationReport&) const = default;
};

/// Scheduler -> executor: the answer to report `seq`.
struct PeriodCommand {
  std::uint32_t executor_id = 0;   ///< key
  std::uint64_t seq = 0;           ///< equals the report's seq
  std::vector<double> periods;     ///< new control periods, s; at most kMaxTasks
  double eta = 1.0;                ///< scale factor the policy chose
  std::int64_t report_wall_ns = 0; ///< echo of UtilisationReport::wall_ns
  std::int64_t wall_ns = 0;        ///< when the command was sent
  std::string policy;              ///< e.g. "ffs"; at most kMaxName bytes
  bool operator==(const PeriodCommand&) const = default;
};

/// Executor -> ideal scheduler only: what a real system cannot measure.
struct TrueExecutionTimes {
  std::uint32_t executor_id = 0;        ///< key
  std::uint64_t seq = 0;                ///< the j of the report it belongs to
  double virtual_time = 0.0;
  std::vector<double> execution_times;  ///< c_i of the control tasks, s
  double others_utilisation = 0.0;      ///< U_others
  bool operator==(const TrueExecutionTimes&) const = default;
};

struct TaskStatistics {
  std::uint32_t task_id = 0;
  std::string name;          ///< at most kMaxName bytes
  std::uint64_t released = 0;
  std::uint64_t completed = 0;
  std::uint64_t missed = 0;  ///< deadline misses
  bool operator==(const TaskStatistics&) const = default;
};

/// Executor -> logger: cumulative job counts since the run started.
struct JobStatistics {
  std::uint32_t executor_id = 0;  ///< key
  std::uint64_t seq = 0;
  double virtual_time = 0.0;
  std::vector<TaskStatistics> tasks;  ///< at most kMaxTasks
  double busy_fraction = 0.0;         ///< busy time / elapsed since the last sample
  bool operator==(const JobStatistics&) const = default;
};

enum class ComponentKind : std::uint32_t { other, plant, executor, scheduler, logger, launcher };

enum class ComponentState : std::uint32_t {
  starting, ready, running, degraded, stopping, stopped, failed
};

/// Every component, on each state change.
struct ComponentStatus {
  std::string component_id;  ///< key; at most kMaxName bytes
  ComponentKind kind = ComponentKind::other;
  ComponentState state = ComponentState::starting;
  double virtual_time = 0.0;
  std::int64_t wall_ns = 0;
  std::string message;       ///< at most kMaxText bytes
  bool operator==(const ComponentStatus&) const = default;
};

/// Every component, periodically: proof of life.
struct Heartbeat {
  std::string component_id;  ///< key; at most kMaxName bytes
  ComponentKind kind = ComponentKind::other;
  std::uint64_t count = 0;
  double virtual_time = 0.0;
  std::int64_t wall_ns = 0;
  bool operator==(const Heartbeat&) const = default;
};

enum class TimeControlKind : std::uint32_t {
  run_start,  ///< a run begins; horizon and run_id are valid
  step,       ///< virtual time has reached virtual_time
  run_end,    ///< the run finished normally
  run_abort   ///< the run stopped early; message says why
};

/// Executor -> everyone (lockstep): the executor owns virtual time.
struct TimeControl {
  std::uint32_t executor_id = 0;  ///< key
  TimeControlKind kind = TimeControlKind::step;
  std::uint64_t seq = 0;
  double virtual_time = 0.0;
  double horizon = 0.0;  ///< s, the run's end time
  std::string run_id;    ///< at most kMaxName bytes
  std::int64_t wall_ns = 0;
  std::string message;   ///< at most kMaxText bytes
  std::uint64_t invocations = 0;  ///< run_end: InvocationRecord samples sent
  std::uint64_t job_events = 0;   ///< run_end: JobEvent entries sent in all batches
  std::uint64_t rejected_commands = 0;  ///< run_end: commands the executor refused
  std::uint64_t foreign_commands = 0;   ///< run_end: commands for another executor id, ignored
  bool operator==(const TimeControl&) const = default;
};

/// Executor -> logger: one FS invocation as the executor decided it.
struct InvocationRecord {
  std::uint32_t executor_id = 0;  ///< key
  std::uint64_t seq = 0;          ///< j, from 0
  std::int64_t t_ns = 0;          ///< virtual time, ns
  double measured_utilisation = 0.0;
  double actual_utilisation = 0.0;  ///< NaN at j = 0
  std::uint32_t outcome = 0;        ///< 0 applied, 1 no answer, 2 rejected (both: fallback)
  std::vector<double> periods;      ///< in force afterwards, s; at most kMaxTasks
  std::int64_t applied_ns = -1;     ///< when they took effect
  bool operator==(const InvocationRecord&) const = default;
};

/// Plant -> logger: one loop's output on the metrics grid, in blocks.
struct PlantTrace {
  std::uint32_t executor_id = 0;  ///< key
  std::uint32_t loop_id = 0;      ///< key
  std::uint64_t first = 0;        ///< grid index of outputs[0]
  double grid_period = 0.0;       ///< s
  std::vector<double> outputs;    ///< at most kMaxTrace
  bool operator==(const PlantTrace&) const = default;
};

/// One entry of the virtual CPU's job log.
struct JobEvent {
  std::int64_t t_ns = 0;
  std::uint32_t task = 0;  ///< kernel task index (FS last)
  std::uint64_t job = 0;
  std::uint32_t kind = 0;  ///< kernel::EventKind
  bool operator==(const JobEvent&) const = default;
};

/// Executor -> logger: the job log, in batches, after the run.
struct JobEventBatch {
  std::uint32_t executor_id = 0;  ///< key
  std::uint64_t seq = 0;          ///< batch number, from 0
  std::vector<JobEvent> events;   ///< at most kMaxJobEvents
  bool operator==(const JobEventBatch&) const = default;
};

}  // namespace fbsched::msg
