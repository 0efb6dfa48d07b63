// SPDX-License-Identifier: Apache-2.0
#pragma once
// The in-process runner (fbsched's embedded default) and its results.

#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/sched/policy.hpp"
#include "fbsched/sim/executor.hpp"

namespace fbsched::sim {

/// Figures of one run, as written to summary.json.
struct Summary {
  std::string scenario, policy;
  double noise = 0.0;
  std::uint64_t seed = 0;
  double duration = 0.0;
  /// Tracking error ERR [m] over the grid: mean, max, and mean per second.
  double mean_error = 0.0, max_error = 0.0;
  std::vector<double> error_per_second;
  /// CPU busy fraction per second, and mean measured Û per second (NaN without FS).
  std::vector<double> actual_utilisation_per_second, measured_utilisation_per_second;
  struct Task {
    std::string name;
    std::uint64_t jobs = 0, completed = 0, deadline_misses = 0;
    std::vector<std::uint64_t> misses_per_second;
  };
  std::vector<Task> tasks;
  std::uint64_t invocations = 0, rejected_commands = 0, unanswered_reports = 0,
                foreign_commands = 0;
  /// valid, degraded or diverged, with when and why (summary.json "valid", "verdict").
  Verdict verdict;
  /// Virtual time the run reached [s]: the duration, or less if it diverged.
  double reached = 0.0;
};

/// Everything one run produces: traces and summary.
struct RunResult {
  config::Scenario scenario;
  std::vector<std::string> loop_names;
  std::vector<std::string> task_names;     // kernel order (FS last, if any)
  std::vector<std::string> control_names;  // control tasks in scenario order
  /// Grid: time, outputs and references per loop, error.
  std::vector<Time> grid_t;
  std::vector<std::vector<double>> position, reference;
  std::vector<double> error;
  std::vector<Invocation> invocations;
  std::vector<Window> windows;
  std::vector<PeriodChange> periods;
  std::vector<kernel::JobEvent> jobs;
  Summary summary;
};

struct SimOptions {
  bool log_jobs = true;
};

/// Runs a scenario in one process with no DDS: executor, plant and scheduler
/// components composed through direct ports. Throws sched::PolicyError for an
/// unknown policy.
[[nodiscard]] RunResult simulate(const config::Scenario& sc, const sched::PolicyRegistry& policies,
                                 SimOptions opt = {});

/// Builds a RunResult from what the components produced: the executor's
/// record and the plant's grid outputs per loop. The in-process runner and
/// the distributed logger both call this, so their outputs are the same bytes
/// (written by report::write_outputs).
/// `fs_task`: whether an FS task ran (it is then the last task in the job log).
[[nodiscard]] RunResult collect(const config::Scenario& sc, bool fs_task,
                                const ExecutorRecord& record,
                                const std::vector<std::vector<double>>& grid_outputs,
                                Time grid_period);

}  // namespace fbsched::sim
