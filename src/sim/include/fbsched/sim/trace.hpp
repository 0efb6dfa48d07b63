// SPDX-License-Identifier: Apache-2.0
#pragma once
// Rebuilding an executor's run from its trace pieces, as the logger receives
// them (in any order, possibly duplicated), and knowing what is still
// missing. Pure: no clock, no I/O, no DDS.

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/sim/executor.hpp"
#include "fbsched/sim/plant_host.hpp"
#include "fbsched/sim/simulate.hpp"

namespace fbsched::sim {

/// Cumulative per-task counts at the end of window k (or, for k == windows,
/// the totals after the run).
struct WindowSample {
  std::uint64_t k = 0;
  double busy_fraction = 0.0;
  struct Task {
    std::uint64_t released = 0, completed = 0, missed = 0;
  };
  std::vector<Task> tasks;
};

struct JobBatch {
  std::uint64_t seq = 0;  ///< batch number, from 0
  std::vector<kernel::JobEvent> events;
};

/// What the executor announces with the end of its run.
struct RunEnd {
  std::uint64_t invocations = 0, job_events = 0, rejected = 0, foreign = 0;
  /// The executor's verdict; a diverged run ended early, at `reached`.
  Verdict verdict;
  Time reached = 0;
};

class TraceAssembler {
 public:
  /// `fs_task`: whether the run has an FS task (policy invoked()).
  TraceAssembler(const config::Scenario& sc, bool fs_task);

  void add(Invocation inv);
  void add(WindowSample w);
  void add(JobBatch b);          ///< a batch seen before is ignored
  void add(const GridBlock& g);  ///< points past the grid are ignored
  void end(const RunEnd& e);

  [[nodiscard]] bool ended() const noexcept { return end_.has_value(); }
  /// The end was announced and every piece it counts is in.
  [[nodiscard]] bool complete() const;
  /// One line naming what is still missing, with a leading space (it follows
  /// a colon), e.g. " grid[0] 3990/4000 grid[1] 4000/4000, invocations 199/200
  /// (first missing 17), job events 5000/5000, windows 201/201".
  [[nodiscard]] std::string missing() const;
  /// Newest invocation time seen [s], for progress.
  [[nodiscard]] double progress() const;

  /// Grid points every loop has, from the first without a gap.
  [[nodiscard]] std::size_t grid_ready() const noexcept;
  /// Grid points of the run: all of them, or up to where a diverged run stopped.
  [[nodiscard]] std::size_t grid_points() const noexcept { return grid_n_; }
  /// Grid outputs of every loop at point k < grid_ready().
  [[nodiscard]] double grid_value(std::size_t loop, std::size_t k) const { return grid_[loop][k]; }
  /// Invocation `seq`, if it is in.
  [[nodiscard]] const Invocation* invocation(std::uint64_t seq) const;
  /// Window k, if it is in and belongs to the run (not the totals).
  [[nodiscard]] std::optional<Window> window(std::size_t k) const;
  /// Job-event batch `seq`, if it is in.
  [[nodiscard]] const std::vector<kernel::JobEvent>* batch(std::uint64_t seq) const;
  /// What is in of a run that did not end, up to the first missing piece of
  /// each trace, and at most `grid_limit` grid points (e.g. those written so
  /// far); summary.reached is the time every trace is in up to [s].
  [[nodiscard]] RunResult partial_result(
      std::size_t grid_limit = std::numeric_limits<std::size_t>::max()) const;

  /// The executor's record exactly as the executor had it. Precondition: complete().
  [[nodiscard]] ExecutorRecord record() const;
  /// Grid outputs per loop.
  [[nodiscard]] const std::vector<std::vector<double>>& grid() const noexcept { return grid_; }
  [[nodiscard]] Time grid_period() const noexcept { return grid_period_; }
  /// collect() over record() and grid(): the run's result. Precondition: complete().
  [[nodiscard]] RunResult result() const;

 private:
  const config::Scenario& sc_;
  bool fs_;
  Time end_time_, grid_period_, window_;
  std::size_t grid_n_, windows_n_;
  std::vector<std::vector<double>> grid_;
  std::vector<std::vector<bool>> grid_have_;
  std::vector<std::size_t> grid_got_;
  std::vector<std::size_t> grid_contig_;  // per loop: points from 0 without a gap
  std::map<std::uint64_t, Invocation> inv_;
  std::map<std::uint64_t, WindowSample> windows_;
  std::map<std::uint64_t, std::vector<kernel::JobEvent>> batches_;
  std::size_t job_events_ = 0;
  std::optional<RunEnd> end_;
};

}  // namespace fbsched::sim
