// SPDX-License-Identifier: Apache-2.0
#pragma once
// A scenario: everything one run of the case study needs, as plain data.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "fbsched/config/yaml.hpp"  // ConfigError
#include "fbsched/core/exec_time.hpp"
#include "fbsched/core/lti.hpp"
#include "fbsched/core/pid.hpp"
#include "fbsched/core/trajectory.hpp"
#include "fbsched/kernel/kernel.hpp"
#include "fbsched/sched/policy.hpp"

namespace fbsched::config {

/// Limits on every scenario value that sizes memory or run time, each checked
/// at its key with a file:line:key error (docs/reliability.md, "Input limits",
/// gives the reasons). A one-hour run of the paper's case study (3.6e6 grid
/// points, 3e6 jobs) is well inside them.
struct Limits {
  static constexpr double max_duration = 86400.0;  ///< s: one day
  /// Task and FS periods and h_max, s. 10 us: a job every 10 us is already
  /// beyond any control loop, and a period of a few ns would release jobs
  /// without end.
  static constexpr double min_period = 1e-5;
  static constexpr double max_period = 1e3;
  static constexpr double min_sample_period = 1e-6;  ///< s: the tracking-error grid
  static constexpr double min_window = 1e-3;         ///< s: the utilisation window
  /// What one run may produce (each costs memory while it runs and a CSV line).
  static constexpr double max_grid_points = 1e7;  ///< duration / metrics.sample_period
  static constexpr double max_windows = 1e7;      ///< duration / metrics.window
  static constexpr double max_jobs = 1e7;         ///< duration x the sum of 1/period, FS included
  static constexpr std::size_t max_tasks = 16;    ///< the wire's MAX_TASKS
  static constexpr std::size_t max_loops = 16;    ///< one control task each
  static constexpr std::size_t max_name = 32;     ///< bytes: loop and task names (MAX_NAME)
  static constexpr std::size_t max_scenario_name = 64;  ///< bytes; it names the output folder
  static constexpr std::size_t max_states = 8;          ///< plant order (MAX_STATE)
  static constexpr std::size_t max_signals = 4;         ///< plant inputs and outputs (MAX_SIGNALS)
  static constexpr std::size_t max_segments = 10000;    ///< exec_time.times entries
  static constexpr std::size_t max_waypoints = 100000;  ///< target.waypoints entries
  static constexpr std::size_t max_sweep_values = 100;  ///< sweep.policies and sweep.noise entries
};

struct LoopSpec {
  /// Loop name, e.g. "x"; used in trace column names.
  std::string name;
  core::StateSpace plant;
  /// Initial state (physical coordinates); zero if empty.
  std::vector<double> initial_state;
};

enum class TaskKind { control, other };

struct TaskSpec {
  std::string name;
  TaskKind kind = TaskKind::other;
  /// Index into Scenario::loops for control tasks.
  std::size_t loop = 0;
  /// Nominal (initial) period [s].
  double period = 0.0;
  /// h_max for control tasks [s].
  double h_max = 0.0;
  /// h_min for control tasks [s] (issue 10): the executor rejects a command
  /// with a shorter period. Default: the smallest mean execution time of the
  /// task's exec_time table, below which the task alone would need more than
  /// the whole CPU (c/h > 1) at every time of the run.
  double h_min = 0.0;
  int priority = 0;
  core::ExecProfile exec;
  core::PidParams pid;
};

struct SchedulerSpec {
  /// Policy settings; name is the policy.
  sched::PolicySpec policy;
  /// T_FS [s].
  double period = 0.02;
  /// Execution time of the FS job [s].
  double exec_time = 0.0001;
  /// FS priority (smallest = highest).
  int priority = 0;
  /// Line of the `policy` key in the file (0 if absent), for messages about it.
  int policy_line = 0;
  /// A policy plug-in to load (docs/plugins.md): `policy: {plugin: FILE}` in
  /// the file (resolved against its directory; policy.name is then empty
  /// until the plug-in is loaded and names its policy), or --policy-plugin.
  std::filesystem::path policy_plugin;
};

using TargetSpec =
    std::variant<core::ArcSpec, std::vector<core::Waypoint>, std::vector<core::SineAxis>>;

/// The execution-time load a run sees (docs/results.md, "Load profiles").
/// Each profile is built from every task's own exec_time table, so it applies
/// to any scenario; c_lo is a task's mean at t = 0, c_hi its largest mean.
enum class LoadProfile {
  paper,    ///< the tables as written (the paper's Table 3 in paper.yaml)
  step,     ///< c_lo, then c_hi from D/4 to 3D/4, then c_lo again (D: the duration)
  ramp150,  ///< linear from c_lo at 0 to f c_lo at D, f = 1.5 / U_lo (nominal load 150 % at D)
  bursty,   ///< control tasks at c_hi; the others at c_lo with bursts of c_hi,
            ///< 0.1 s long every 0.3 s from 0.2 s on
};
[[nodiscard]] const char* to_string(LoadProfile p) noexcept;

struct LoadSpec {
  LoadProfile profile = LoadProfile::paper;
  /// A different processor: every execution time (the tasks' and the FS job's) times this.
  double exec_scale = 1.0;
};

struct SweepSpec {
  std::vector<std::string> policies{"open", "ideal", "ffs"};
  std::vector<double> noise{0.0, 0.05, 0.1, 0.2};
  /// Number of seeds: seed, seed+1, ..., seed+seeds-1.
  int seeds = 10;
};

struct Scenario {
  std::string name = "scenario";
  /// File it was read from (for messages and relative paths).
  std::filesystem::path source;
  /// Run length [s].
  double duration = 4.0;
  std::uint64_t seed = 1;
  kernel::Scheduling scheduling = kernel::Scheduling::fixed_priority;
  /// What set_period does to the already-scheduled release (TrueTime 2.0: keep it).
  kernel::SetPeriod set_period = kernel::SetPeriod::keep_release;
  /// r: standard deviation of the utilisation measurement noise delta.
  double utilisation_noise = 0.0;
  /// Sampling period of the tracking-error grid [s].
  double sample_period = 0.001;
  /// Window for actual (busy-fraction) utilisation [s]; divides 1 s.
  double window = 0.02;
  /// The run has stopped tracking when ERR exceeds this [m] (metrics.diverge_above):
  /// it ends there as diverged. The paper's open loop leaves the path by tens to
  /// hundreds of metres in 4 s, which is its result (Fig. 5); the default only
  /// catches runs that have left any physical meaning (and numerical blow-ups).
  double diverge_above = 1e6;
  std::vector<LoopSpec> loops;
  std::vector<TaskSpec> tasks;
  SchedulerSpec scheduler;
  /// The load profile, already applied to tasks[].exec and scheduler.exec_time.
  LoadSpec load;
  TargetSpec target = core::ArcSpec{};
  SweepSpec sweep;

  [[nodiscard]] std::vector<std::size_t> control_tasks() const;
  [[nodiscard]] std::unique_ptr<core::Trajectory> make_target() const;
};

/// The run parameters that a command line or a deployment's `run:` block
/// override, the same for every component of a run.
struct RunOverrides {
  std::optional<std::string> policy;  ///< scheduler.policy
  std::optional<double> noise;        ///< the utilisation noise r
  std::optional<std::uint64_t> seed;  ///< the scenario seed
  std::optional<double> duration;     ///< the run length [s]
  /// scheduler.policy_plugin; without `policy`, the run uses the plug-in's policy.
  std::optional<std::filesystem::path> policy_plugin;
};
/// Applies the overrides that are set. The one place that does, so the
/// launcher and every component compute the same scenario. A duration is
/// checked against Limits as the file's would be: ConfigError at key
/// "duration" of sc.source.
void apply(Scenario& sc, const RunOverrides& o);

/// Why `sc` exceeds a run-size limit (grid points, windows, jobs), or empty.
/// load_scenario() and apply() fail with it.
[[nodiscard]] std::string run_size_problem(const Scenario& sc);

/// Reads and validates a scenario file. Relative paths inside it (fuzzy
/// table, design) are resolved against the file's directory. Throws
/// ConfigError naming the file, line and key.
[[nodiscard]] Scenario load_scenario(const std::filesystem::path& file);
/// The same from a string; `name` stands in for the file name in messages.
[[nodiscard]] Scenario parse_scenario(const std::string& yaml, const std::string& name,
                                      const std::filesystem::path& base_dir = {});

}  // namespace fbsched::config
