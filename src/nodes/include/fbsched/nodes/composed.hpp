// SPDX-License-Identifier: Apache-2.0
#pragma once
// A composed run: the plant, scheduler, logger and executor nodes of a
// distributed deployment, on one runtime over the in-process transport, in
// one thread. Its outputs are the same bytes as `fbsched simulate` and as the
// distributed runs, because the same node classes compute them.

#include <filesystem>

#include "fbsched/config/scenario.hpp"
#include "fbsched/node/runtime.hpp"
#include "fbsched/sched/policy.hpp"
#include "fbsched/sim/simulate.hpp"

namespace fbsched::nodes {

struct ComposedOptions {
  /// Where the logger writes the outputs; empty: in memory only.
  std::filesystem::path out;
  /// Keep the kernel's job log (jobs.csv).
  bool log_jobs = true;
};

struct ComposedResult {
  node::RunReport report;
  /// The logger's result, if the run completed.
  std::optional<sim::RunResult> result;
};

/// Runs the scenario composed. Throws sched::PolicyError for an unknown policy.
[[nodiscard]] ComposedResult run_composed(const config::Scenario& sc,
                                          const sched::PolicyRegistry& registry,
                                          ComposedOptions options = {});

}  // namespace fbsched::nodes
