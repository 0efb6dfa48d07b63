// SPDX-License-Identifier: Apache-2.0
#pragma once
// The control-task executor: hosts the virtual CPU, the control tasks (PID +
// plant port), the non-control tasks and the FS task that talks to the
// scheduler port. It owns virtual time.

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/core/exec_time.hpp"
#include "fbsched/core/pid.hpp"
#include "fbsched/core/rng.hpp"
#include "fbsched/core/trajectory.hpp"
#include "fbsched/kernel/kernel.hpp"
#include "fbsched/sim/acceptance.hpp"
#include "fbsched/sim/ports.hpp"

namespace fbsched::sim {

/// One FS invocation as the executor saw it.
struct Invocation {
  std::uint64_t seq = 0;
  Time t = 0;
  double measured_utilisation = 0.0;
  /// CPU busy fraction since the previous invocation (NaN at the first).
  double actual_utilisation = 0.0;
  /// Periods in force after the invocation: the command's, or the fallback's.
  std::vector<double> periods;
  /// What happened to the scheduler's answer (see sim::Outcome).
  using Outcome = sim::Outcome;
  Outcome outcome = Outcome::applied;
  /// When the periods took effect (the FS job's completion); -1 if never.
  Time applied_at = -1;
  /// The scheduler whose command was applied (Command::sender); empty if none was.
  std::string commanded_by{};
};

/// One utilisation window (Scenario::window long).
struct Window {
  Time t0 = 0, t1 = 0;
  double busy_fraction = 0.0;
  /// Cumulative deadline misses (counted at job completion) per scenario task at t1.
  std::vector<std::uint64_t> missed;
};

struct PeriodChange {
  Time t = 0;
  std::vector<double> periods;
};

struct TaskTotals {
  std::uint64_t arrivals = 0, completed = 0, deadline_misses = 0;
};

/// Everything an executor run produces, as plain data: what the logger
/// rebuilds from DDS messages, and what collect() turns into traces.
/// Whether a run's result can be trusted. `diverged`: the tracking error
/// left the scenario's bound (or a sample was not finite) and the run stopped
/// there; `degraded`: the run went on, but a bound on its timing was passed
/// (real time) or the scheduler's commands were missing (fallback).
struct Verdict {
  enum class Kind : std::uint8_t { valid, degraded, diverged };
  Kind kind = Kind::valid;
  /// Virtual time of the first problem [s] (NaN while valid).
  double at = std::numeric_limits<double>::quiet_NaN();
  /// The first problem, in words.
  std::string reason;
  [[nodiscard]] bool valid() const noexcept { return kind == Kind::valid; }
  /// Records a problem; a divergence outranks a degradation, and the first of a kind is kept.
  void mark(Kind k, double t, std::string why);
};

[[nodiscard]] std::string_view to_string(Verdict::Kind k) noexcept;

/// "diverged at t = T s: tracking error E m above the bound B m (metrics.diverge_above)", the
/// verdict's reason wherever a finite tracking error passes the scenario's bound.
[[nodiscard]] std::string divergence_reason(double t, double err, double bound);

struct ExecutorRecord {
  std::vector<Invocation> invocations;
  std::vector<Window> windows;
  std::vector<kernel::JobEvent> jobs;
  /// Per scenario task, after the run (unfinished overdue jobs counted).
  std::vector<TaskTotals> totals;
  /// Commands refused for any reason (bad values, stale or duplicate seq).
  std::uint64_t rejected = 0;
  /// Commands addressed to another executor id: never applied, only counted.
  std::uint64_t foreign = 0;
  Verdict verdict;
  /// Where the run ended: the duration, or earlier if it diverged.
  Time reached = 0;
};

struct ExecutorSettings {
  /// Run the FS task (false for open loop).
  bool fs_task = true;
  /// Keep the kernel's job log.
  bool log_jobs = true;
  /// Real time: the scheduler port answers with the newest command received
  /// so far (for an earlier report), applied at this FS job's completion; no
  /// new command means the periods are held, and the fallback applies only
  /// after `fallback_after` invocations in a row without one.
  bool realtime = false;
  std::uint32_t fallback_after = 5;
  /// The schedulers whose commands this executor obeys (CommandAcceptance); empty: any.
  std::vector<std::string> bound_schedulers{};
};

class Executor final : private kernel::Hooks {
 public:
  /// `scheduler` may be null only when settings.fs_task is false.
  Executor(const config::Scenario& sc, PlantPort& plant, SchedulerPort* scheduler,
           ExecutorSettings settings);

  /// Runs the whole scenario.
  void run();

  /// Runs up to t (exclusive), recording each window as it completes; run() calls it to the end.
  void run_until(Time t);
  /// Ends the run: counts overdue jobs, fills the totals, finishes the plant.
  void finish();
  /// Called after each window completes (window index, window); e.g. to publish it.
  void on_window(std::function<void(std::size_t, const Window&)> f) { window_hook_ = std::move(f); }
  /// Called after each invocation is decided; e.g. to publish it.
  void on_invocation(std::function<void(const Invocation&)> f) { invocation_hook_ = std::move(f); }

  [[nodiscard]] const kernel::Kernel& kernel() const noexcept { return kernel_; }
  /// The job log so far, which the executor then forgets (a streamed run);
  /// finish() puts only the rest into record().jobs.
  [[nodiscard]] std::vector<kernel::JobEvent> take_job_log() noexcept { return kernel_.take_log(); }
  [[nodiscard]] const ExecutorRecord& record() const noexcept { return record_; }
  /// Index of the FS task in the kernel, or kernel().size() if none.
  [[nodiscard]] std::size_t fs_index() const noexcept { return fs_; }
  [[nodiscard]] Time now() const noexcept { return kernel_.now(); }
  [[nodiscard]] Time end() const noexcept { return end_; }
  /// True once the tracking error has left the bound: the run ends where the
  /// kernel stopped (end() moves there) and the verdict says when and why.
  [[nodiscard]] bool diverged() const noexcept {
    return record_.verdict.kind == Verdict::Kind::diverged;
  }
  /// A problem seen outside (real-time timing, missing commands): the run goes on.
  void mark_degraded(Time t, std::string why);

  /// The one judge of the scheduler's commands.
  [[nodiscard]] const CommandAcceptance& acceptance() const noexcept { return accept_; }

 private:
  kernel::Time on_arrival(std::size_t task, std::uint64_t job, kernel::Time t) override;
  void on_start(std::size_t task, const kernel::Job& job, kernel::Time t) override;
  void on_finish(std::size_t task, const kernel::Job& job, kernel::Time t) override;
  void check_tracking(std::size_t loop, double y, Time t);
  static std::vector<kernel::TaskParams> task_params(const config::Scenario& sc, bool fs);

  const config::Scenario& sc_;
  PlantPort& plant_;
  SchedulerPort* scheduler_;
  ExecutorSettings settings_;
  std::unique_ptr<core::Trajectory> target_;
  kernel::Kernel kernel_;
  std::size_t fs_;
  std::vector<std::size_t> control_;      // kernel index of each control task
  std::vector<int> control_slot_;         // task -> control slot, or -1
  std::vector<double> h_;                 // current period of every scenario task [s]
  std::vector<double> last_exec_;         // c of each task's latest arrival [s]
  std::vector<double> done_exec_;         // execution time of jobs completed since the last FS [s]
  std::vector<std::uint32_t> done_jobs_;  // and their number
  std::vector<Time> last_sample_;  // previous sampling instant per task, -1 before (h: measured)
  std::vector<double> u_;          // pending actuation per task
  std::vector<core::ExecTimeModel> exec_;
  std::vector<core::Pid> pid_;
  core::Rng noise_;
  std::vector<double> ref_;
  std::vector<double> loop_error_;  // latest reference - sample per loop [m]
  std::vector<double> pending_;     // periods to apply at the FS job's completion
  Time last_fs_ = 0;
  Time last_fs_busy_ = 0;
  std::uint64_t seq_ = 0;
  CommandAcceptance accept_;
  Time end_, window_;
  Time next_window_ = 0;
  Time window_busy_ = 0;
  bool finished_ = false;
  ExecutorRecord record_;
  std::function<void(std::size_t, const Window&)> window_hook_;
  std::function<void(const Invocation&)> invocation_hook_;
};

}  // namespace fbsched::sim
