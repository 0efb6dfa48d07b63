// SPDX-License-Identifier: Apache-2.0
#pragma once
// A sweep: every policy at every noise level, over consecutive seeds, run
// in-process on a pool of threads. The rows come out in the same order and
// with the same numbers whatever the number of threads.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/sched/policy.hpp"
#include "fbsched/sim/simulate.hpp"

namespace fbsched::sim {

struct SweepSpec {
  std::vector<std::string> policies;
  std::vector<double> noise;
  /// Seeds base.seed, base.seed + 1, ..., base.seed + seeds - 1 per cell.
  int seeds = 1;
  /// Worker threads (at least one is used).
  unsigned jobs = 1;
};

/// One cell of the sweep: a policy at one noise level, one summary per seed.
struct SweepRow {
  std::string policy;
  double noise = 0.0;
  std::vector<Summary> runs;
};

/// Called after each run (failed ones included) with the runs done so far and
/// the total; never concurrently.
using SweepProgress = std::function<void(std::size_t done, std::size_t total)>;

/// The cells, in order: each policy at each noise level, except open and
/// ideal, which do not read Û and so run once, at noise 0.
[[nodiscard]] std::vector<SweepRow> sweep_cells(const SweepSpec& spec);

/// Runs the sweep (without job logs). The first exception a run throws is
/// rethrown once the workers have stopped (e.g. sched::PolicyError).
[[nodiscard]] std::vector<SweepRow> sweep(const config::Scenario& base,
                                          const sched::PolicyRegistry& policies,
                                          const SweepSpec& spec,
                                          const SweepProgress& progress = {});

}  // namespace fbsched::sim
