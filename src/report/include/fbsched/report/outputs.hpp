// SPDX-License-Identifier: Apache-2.0
#pragma once
// A run's output files: what `fbsched simulate`, the logger and the composed
// run write. Every number is printed with a fixed %.10g, so identical runs
// give identical bytes.

#include <filesystem>
#include <string>

#include "fbsched/sim/simulate.hpp"

namespace fbsched::report {

/// Writes trajectory.csv, scheduler.csv, periods.csv, utilisation.csv,
/// jobs.csv and summary.json into dir (created if needed). Throws
/// std::runtime_error naming a file that cannot be written.
void write_outputs(const sim::RunResult& r, const std::filesystem::path& dir);
[[nodiscard]] std::string summary_json(const sim::Summary& s);

}  // namespace fbsched::report
