// SPDX-License-Identifier: Apache-2.0
#pragma once
// The process supervisor behind `fbsched-launch`: starts a deployment's
// processes, watches them, and stops all of them when the run ends, fails,
// times out or is interrupted. POSIX/Linux only (setpgid, prctl, signalfd).

#include <cstddef>
#include <string>
#include <vector>

#include "fbsched/launch/deployment.hpp"

namespace fbsched::launch {

enum class DisplayMode {
  /// Live table if stdout is a terminal (and TERM is not "dumb"), else lines.
  automatic,
  /// Live multi-line table, redrawn at most 5 times a second.
  live,
  /// One line per state change, plus a progress line at most once a second.
  lines,
  /// Errors only.
  quiet,
};

struct SupervisorOptions {
  /// Seconds between SIGTERM and SIGKILL of a process group.
  double grace = 3.0;
  DisplayMode display = DisplayMode::automatic;
  /// A process that exits 3 (its result degraded) does not make the run's exit non-zero.
  bool accept_degraded = false;
};

/// Exit statuses by which a process says its run completed but the result is
/// not valid: 3 degraded, 4 diverged (docs/cli.md). Not a failure of the
/// process: the run goes on, and the launcher exits with the worst of them.
inline constexpr int kResultDegraded = 3;
inline constexpr int kResultDiverged = 4;

/// How a run ended.
enum class Ending {
  /// Every `until: exit` process exited 0 and every server stopped cleanly.
  success,
  /// The `until: exit` processes succeeded but a server did not stop cleanly
  /// (non-zero exit, or SIGKILL after the grace period).
  unclean_stop,
  /// A process exited non-zero, died by a signal, or could not be started.
  process_failed,
  timeout,
  /// The launcher got SIGINT, SIGTERM or SIGHUP.
  interrupted,
};

struct Outcome {
  Ending ending = Ending::success;
  /// The launcher's exit status: 0 Success; 1 UncleanStop, ProcessFailed,
  /// Timeout; 128 + signal number for Interrupted (130 for SIGINT).
  int exit_code = 0;
  /// One line saying why, empty on success.
  std::string reason;
};

/// Runs the deployment to its end and returns how it ended. Blocks.
///
/// Each process runs in its own process group with PR_SET_PDEATHSIG(SIGKILL),
/// stdin from /dev/null and stdout/stderr captured into
/// `<out>/logs/<name>.log`. Stopping a process means SIGTERM to its group,
/// then SIGKILL to the group after `grace` seconds. Every child is reaped
/// before this returns, and so is every grandchild that was left in a group
/// (the caller becomes a child subreaper for the duration).
///
/// Preconditions: the calling process is single-threaded (PDEATHSIG follows
/// the forking thread, and the signal mask is process-wide) and has no other
/// children. While it runs, SIGINT, SIGTERM, SIGHUP and SIGCHLD are blocked
/// and read through a signalfd; SIGPIPE is ignored. The previous mask and
/// dispositions are restored before it returns.
///
/// Errors: a process that cannot be started (fork or exec failure) ends the
/// run as ProcessFailed. Throws std::system_error only when the supervisor
/// itself cannot work (no pipes, signalfd or log directory), before any
/// process is started.
[[nodiscard]] Outcome supervise(const Deployment& d, const SupervisorOptions& options);

/// One row of the live display.
struct ProcessView {
  std::string name;
  int pid = 0;  ///< 0 before the process starts
  std::string vendor, state;
  double virtual_time = 0.0;
  bool has_time = false;
  std::string message;
};

/// The live display's lines: a heading, a header row and one row per process,
/// each cut to `width` columns so that the cursor arithmetic stays exact.
[[nodiscard]] std::vector<std::string> render_display(const std::string& deployment,
                                                      double wall_seconds,
                                                      const std::vector<ProcessView>& rows,
                                                      std::size_t width);

/// "exited with status 3", "was killed by signal 9 (Killed)" for a waitpid status.
[[nodiscard]] std::string describe_wait_status(int status);

}  // namespace fbsched::launch
