// SPDX-License-Identifier: Apache-2.0
#pragma once
// The seams between the components. The executor talks to the plant and the
// scheduler only through these ports, so the same Executor runs in-process
// (direct calls) or distributed (DDS adapters in components/).

#include <cstdint>
#include <optional>
#include <vector>

#include "fbsched/kernel/kernel.hpp"
#include "fbsched/sched/host.hpp"
#include "fbsched/sched/policy.hpp"

namespace fbsched::sim {

using kernel::Time;

/// The executor's view of the plant, in lockstep: time only moves forward.
class PlantPort {
 public:
  virtual ~PlantPort() = default;
  /// Output of `loop` at virtual time t (the plant advances to t).
  virtual double sample(std::size_t loop, Time t) = 0;
  /// Holds input u on `loop` from time t on.
  virtual void actuate(std::size_t loop, Time t, double u) = 0;
  /// The run ends at t: every loop advances to t.
  virtual void finish(Time t) = 0;
};

/// Published by the executor at each FS invocation.
struct Report {
  std::uint64_t seq = 0;
  Time t = 0;
  /// Û(j), noisy and clipped.
  double measured_utilisation = 0.0;
  /// Current control-task periods [s].
  std::vector<double> periods;
  /// What the kernel measures: the mean execution time of each control task's
  /// jobs completed since the previous report [s], 0 if none completed.
  std::vector<double> exec_times;
  /// The non-control tasks' current mode: their nominal utilisation sum c-bar_k(t)/h_k.
  double load_utilisation = 0.0;
  /// Ground truth for the ideal policy (a diagnostic, see docs/deploy.md).
  sched::Truth truth;
};

/// The scheduler's answer to one report.
struct Command {
  std::uint64_t seq = 0;
  std::vector<double> periods;
  /// The sending scheduler's id (PeriodCommand.scheduler_id; kLocalScheduler in process).
  std::string sender{};
};

/// The scheduler's id in process: the same as the shipped deployments' scheduler,
/// so scheduler.csv's commanded_by is the same in and out of process.
inline constexpr const char* kLocalScheduler = "scheduler";

class CommandAcceptance;
struct Answer;

/// The executor's view of the feedback scheduler.
class SchedulerPort {
 public:
  virtual ~SchedulerPort() = default;
  /// Sends the report and collects the answer: every candidate command is
  /// offered to `accept` exactly once, and the accepted one (if any) returned.
  virtual Answer decide(const Report& report, CommandAcceptance& accept) = 0;
};

/// Runs a policy in the same process, through the same host as the scheduler
/// node, so an observation is built in one place.
class LocalScheduler final : public SchedulerPort {
 public:
  /// Throws sched::PolicyError for an unknown policy or a bad setting. The
  /// registry must outlive the scheduler.
  LocalScheduler(const sched::PolicyRegistry& registry, sched::PolicySpec spec);
  Answer decide(const Report& report, CommandAcceptance& accept) override;
  /// False for open loop: the executor then runs no FS task.
  [[nodiscard]] bool invoked() const noexcept { return host_.invoked(); }
  [[nodiscard]] const sched::SchedulerHost& host() const noexcept { return host_; }

 private:
  sched::SchedulerHost host_;
  std::vector<sched::Decision> out_;  // reused: no allocation per decision for the list
};

}  // namespace fbsched::sim
