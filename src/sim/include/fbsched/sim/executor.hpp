#pragma once
// The control-task executor: hosts the virtual CPU, the control tasks (PID +
// plant port), the non-control tasks and the FS task that talks to the
// scheduler port. It owns virtual time.

#include <memory>
#include <optional>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/core/exec_time.hpp"
#include "fbsched/core/pid.hpp"
#include "fbsched/core/rng.hpp"
#include "fbsched/core/trajectory.hpp"
#include "fbsched/kernel/kernel.hpp"
#include "fbsched/sim/ports.hpp"

namespace fbsched::sim {

/// One FS invocation as the executor saw it.
struct Invocation {
  std::uint64_t seq = 0;
  Time t = 0;
  double measured_utilisation = 0.0;
  /// CPU busy fraction since the previous invocation (NaN at the first).
  double actual_utilisation = 0.0;
  /// Periods in force after the invocation (the command, if applied).
  std::vector<double> periods;
  /// What happened to the command.
  enum class Outcome : std::uint8_t { Applied, NoAnswer, Rejected } outcome = Outcome::Applied;
};

/// One utilisation window (Scenario::window long).
struct Window {
  Time t0 = 0, t1 = 0;
  double busy_fraction = 0.0;
};

struct PeriodChange {
  Time t = 0;
  std::vector<double> periods;
};

struct ExecutorSettings {
  /// Run the FS task (false for open loop).
  bool fs_task = true;
  /// Keep the kernel's job log.
  bool log_jobs = true;
};

class Executor final : private kernel::Hooks {
 public:
  /// `scheduler` may be null only when settings.fs_task is false.
  Executor(const config::Scenario& sc, PlantPort& plant, SchedulerPort* scheduler,
           ExecutorSettings settings);

  /// Runs the whole scenario.
  void run();

  [[nodiscard]] const kernel::Kernel& kernel() const noexcept { return kernel_; }
  [[nodiscard]] const std::vector<Invocation>& invocations() const noexcept { return invocations_; }
  [[nodiscard]] const std::vector<Window>& windows() const noexcept { return windows_; }
  [[nodiscard]] const std::vector<PeriodChange>& period_changes() const noexcept { return changes_; }
  /// Deadline misses per task (scenario order) per second of the run.
  [[nodiscard]] const std::vector<std::vector<std::uint64_t>>& misses_per_second() const noexcept {
    return misses_per_second_;
  }
  [[nodiscard]] std::uint64_t rejected_commands() const noexcept { return rejected_; }
  [[nodiscard]] std::uint64_t unanswered_reports() const noexcept { return unanswered_; }
  /// Index of the FS task in the kernel, or kernel().size() if none.
  [[nodiscard]] std::size_t fs_index() const noexcept { return fs_; }

  /// Why a command is refused, or nullopt if it is valid for this report.
  [[nodiscard]] std::optional<std::string> validate(const Command& c, std::uint64_t seq) const;

 private:
  kernel::Time on_arrival(std::size_t task, std::uint64_t job, kernel::Time t) override;
  void on_start(std::size_t task, const kernel::Job& job, kernel::Time t) override;
  void on_finish(std::size_t task, const kernel::Job& job, kernel::Time t) override;
  static std::vector<kernel::TaskParams> task_params(const config::Scenario& sc, bool fs);

  const config::Scenario& sc_;
  PlantPort& plant_;
  SchedulerPort* scheduler_;
  ExecutorSettings settings_;
  std::unique_ptr<core::Trajectory> target_;
  kernel::Kernel kernel_;
  std::size_t fs_;
  std::vector<std::size_t> control_;   // kernel index of each control task
  std::vector<int> control_slot_;      // task -> control slot, or -1
  std::vector<double> h_;              // current period of every scenario task [s]
  std::vector<double> last_exec_;      // c of each task's latest arrival [s]
  std::vector<double> u_;              // pending actuation per task
  std::vector<core::ExecTimeModel> exec_;
  std::vector<core::Pid> pid_;
  core::Rng noise_;
  std::vector<double> ref_;
  std::optional<Command> pending_;
  Time last_fs_ = 0;
  Time last_fs_busy_ = 0;
  std::uint64_t seq_ = 0;
  std::uint64_t rejected_ = 0, unanswered_ = 0;
  std::vector<Invocation> invocations_;
  std::vector<Window> windows_;
  std::vector<PeriodChange> changes_;
  std::vector<std::vector<std::uint64_t>> misses_per_second_;
};

}  // namespace fbsched::sim
