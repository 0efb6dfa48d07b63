// SPDX-License-Identifier: Apache-2.0
#pragma once
// Results tables printed by `fbsched simulate` and `fbsched sweep`.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "fbsched/sim/simulate.hpp"
#include "fbsched/sim/sweep.hpp"
#include "fbsched/sim/sweep_stats.hpp"

namespace fbsched::report {

void print_run(std::ostream& os, const sim::Summary& s);

/// One sweep cell (sim::sweep computes them; this only prints them).
using SweepRow = sim::SweepRow;
void print_sweep(std::ostream& os, const std::string& scenario, int seeds,
                 const std::vector<SweepRow>& rows);
void write_sweep_csv(const std::filesystem::path& file, const std::vector<SweepRow>& rows);

/// One CSV line per cell: policy, noise, runs, then the error statistics [m]
/// (error_mean, error_sd, error_median, error_p95, error_p99, error_max,
/// runs_above, threshold; threshold empty without one), misses_mean_<task> and
/// misses_max_<task> per task, u_error, u_worst_after_1s, u_worst_mean_after_1s.
/// Non-finite values are the empty field (docs/outputs.md). Throws OutputError
/// naming the file if it cannot be written.
void write_stats_csv(const std::filesystem::path& file, const std::vector<sim::CellStats>& cells,
                     std::optional<double> threshold = std::nullopt);

}  // namespace fbsched::report

namespace fbsched::report {
/// Reads a summary.json written by report::write_outputs (or the logger).
/// Throws std::runtime_error naming the file on a missing or malformed file.
[[nodiscard]] sim::Summary read_summary(const std::filesystem::path& file);
}  // namespace fbsched::report
