// SPDX-License-Identifier: Apache-2.0
#pragma once
// The in-process runner (fbsched's embedded default) and its results.

#include <limits>
#include <span>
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
  /// Invocations that fell back (no answer, or every candidate rejected), and the
  /// virtual times of the first and last of them [s] (NaN if none).
  std::uint64_t fallback_invocations = 0;
  double fallback_first = std::numeric_limits<double>::quiet_NaN();
  double fallback_last = std::numeric_limits<double>::quiet_NaN();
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

/// Receives a run's traces as they are made, each kind in order
/// (report::TraceFiles writes them to the trace files).
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  /// First, before any row: the run's column names (the traces are empty).
  virtual void begin(const RunResult& names) = 0;
  /// One grid point: each loop's output and reference, and the tracking error.
  virtual void grid(Time t, std::span<const double> position, std::span<const double> reference,
                    double error) = 0;
  virtual void invocation(const Invocation& inv) = 0;
  virtual void period(const PeriodChange& p) = 0;
  virtual void window(const Window& w) = 0;
  virtual void job(const kernel::JobEvent& e) = 0;
};

/// Runs a scenario like simulate(), but hands every trace row to `sink` as
/// soon as it is final and keeps none of them, so memory does not grow with
/// the duration (only the invocations and windows, about 200 bytes per FS
/// period). The rows and the summary are exactly simulate()'s; the result's
/// trace vectors are left empty. `sink` may throw (a write that failed).
[[nodiscard]] RunResult simulate_streamed(const config::Scenario& sc,
                                          const sched::PolicyRegistry& policies, TraceSink& sink,
                                          SimOptions opt = {});

/// Runs a scenario in one process with no DDS: executor, plant and scheduler
/// components composed through direct ports. Throws sched::PolicyError for an
/// unknown policy.
[[nodiscard]] RunResult simulate(const config::Scenario& sc, const sched::PolicyRegistry& policies,
                                 SimOptions opt = {});

/// The tracking error ERR at one grid point: the Euclidean distance between
/// the outputs and the references (one sum, in loop order, wherever it is computed).
[[nodiscard]] double tracking_error(std::span<const double> position,
                                    std::span<const double> reference) noexcept;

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
