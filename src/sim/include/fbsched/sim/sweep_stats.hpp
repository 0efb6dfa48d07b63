// SPDX-License-Identifier: Apache-2.0
#pragma once
// Statistics of a sweep cell over its seeds: the tail of the mean tracking
// error (median, p95, p99, max, runs above a threshold), deadline misses and
// the utilisation error. `fbsched sweep` prints them after the main table and
// writes them with --stats (report::write_stats_csv); scripts/compare-policies.sh builds the
// comparison tables of docs/results.md from that file.

#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "fbsched/sim/sweep.hpp"

namespace fbsched::sim {

/// The q-quantile (0 <= q <= 1) of `values` by linear interpolation between
/// order statistics (Hyndman and Fan's type 7, numpy's and R's default):
/// with x sorted ascending and n values, h = q (n - 1),
/// Q = x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]).
/// NaN sorts above +inf; an interpolation that touches a non-finite value
/// gives it (NaN wins). Empty input gives NaN.
[[nodiscard]] double quantile(std::vector<double> values, double q);

/// Distribution of one figure over the runs of a cell.
struct Tail {
  std::size_t n = 0;
  /// Mean and sample standard deviation (n - 1); sd is NaN for n < 2.
  double mean = 0.0, sd = 0.0;
  double median = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;
  /// Runs strictly above the threshold (NaN counts as above); 0 without one.
  std::size_t above = 0;
};

/// The tail of `values`; `threshold` in the values' unit.
[[nodiscard]] Tail tail(const std::vector<double>& values,
                        std::optional<double> threshold = std::nullopt);

/// The statistics of one sweep cell.
struct CellStats {
  std::string policy;
  double noise = 0.0;
  /// Mean tracking error of each run [m]; a run that diverged (its verdict,
  /// or a non-finite error) counts as infinite.
  Tail error;
  /// Runs that diverged.
  std::size_t diverged = 0;
  /// Runs whose verdict is degraded (a command rejected and the fallback run, real time not
  /// held): in the figures, but not the policy's result alone.
  std::size_t degraded = 0;
  /// Deadline misses per run, per task (the runs' task order): mean and max over runs.
  std::vector<std::string> task_names;
  std::vector<double> misses_mean, misses_max;
  /// Utilisation error of a run: the mean over the seconds it reached of |actual U - U_R|.
  /// Its mean over the runs, and the largest |actual U - U_R| of any second
  /// of any run after the first second (the start-up, when the non-control
  /// load is lighter).
  double u_error = 0.0, u_worst_after_1s = 0.0;
  /// Largest |mean over runs of actual U in second s - U_R| for s >= 1.
  double u_worst_mean_after_1s = 0.0;
};

/// Statistics of every cell; `u_ref` is U_R, `threshold` [m] for Tail::above.
[[nodiscard]] std::vector<CellStats> sweep_stats(const std::vector<SweepRow>& rows, double u_ref,
                                                 std::optional<double> threshold = std::nullopt);

/// The tail table, errors in mm:
/// policy, r, runs, mean, sd, median, p95, p99, max, degraded runs (and "> T mm" with a
/// threshold).
/// A NaN prints "-", an infinite error "diverged". report::write_stats_csv() writes the same as
/// CSV.
void print_tails(std::ostream& os, const std::vector<CellStats>& cells,
                 std::optional<double> threshold = std::nullopt);

}  // namespace fbsched::sim
