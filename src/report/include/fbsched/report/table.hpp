// SPDX-License-Identifier: Apache-2.0
#pragma once
// Results tables printed by `fbsched simulate` and `fbsched sweep`.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "fbsched/sim/simulate.hpp"
#include "fbsched/sim/sweep.hpp"

namespace fbsched::report {

void print_run(std::ostream& os, const sim::Summary& s);

/// One sweep cell (sim::sweep computes them; this only prints them).
using SweepRow = sim::SweepRow;
void print_sweep(std::ostream& os, const std::string& scenario, int seeds,
                 const std::vector<SweepRow>& rows);
void write_sweep_csv(const std::filesystem::path& file, const std::vector<SweepRow>& rows);

}  // namespace fbsched::report

namespace fbsched::report {
/// Reads a summary.json written by report::write_outputs (or the logger).
/// Throws std::runtime_error naming the file on a missing or malformed file.
[[nodiscard]] sim::Summary read_summary(const std::filesystem::path& file);
}  // namespace fbsched::report
