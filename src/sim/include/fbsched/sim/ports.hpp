#pragma once
// The seams between the components. The executor talks to the plant and the
// scheduler only through these ports, so the same Executor runs in-process
// (direct calls) or distributed (DDS adapters in components/).

#include <cstdint>
#include <optional>
#include <vector>

#include "fbsched/kernel/kernel.hpp"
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
  /// Ground truth for the ideal policy (a diagnostic, see docs/deploy.md).
  sched::Truth truth;
};

/// The scheduler's answer to one report.
struct Command {
  std::uint64_t seq = 0;
  std::vector<double> periods;
};

/// The executor's view of the feedback scheduler.
class SchedulerPort {
 public:
  virtual ~SchedulerPort() = default;
  /// The command for this report, or nullopt if no scheduler answered in time.
  virtual std::optional<Command> decide(const Report& report) = 0;
};

/// Runs a policy in the same process.
class LocalScheduler final : public SchedulerPort {
 public:
  explicit LocalScheduler(sched::Policy& policy) : policy_(policy) {}
  std::optional<Command> decide(const Report& report) override {
    sched::Observation obs;
    obs.seq = report.seq;
    obs.time = kernel::to_seconds(report.t);
    obs.measured_utilisation = report.measured_utilisation;
    obs.periods = report.periods;
    if (policy_.needs_truth()) obs.truth = &report.truth;
    Command c{report.seq, std::vector<double>(report.periods.size())};
    policy_.decide(obs, c.periods);
    return c;
  }

 private:
  sched::Policy& policy_;
};

}  // namespace fbsched::sim
