// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sim/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace fbsched::sim {

std::vector<SweepRow> sweep_cells(const SweepSpec& spec) {
  std::vector<SweepRow> cells;
  for (const auto& p : spec.policies) {
    if (p == "open" || p == "ideal") {
      cells.push_back({p, 0.0, {}});
      continue;
    }
    for (double r : spec.noise) cells.push_back({p, r, {}});
  }
  return cells;
}

std::vector<SweepRow> sweep(const config::Scenario& base, const sched::PolicyRegistry& policies,
                            const SweepSpec& spec, const SweepProgress& progress) {
  std::vector<SweepRow> rows = sweep_cells(spec);
  const auto seeds = static_cast<std::size_t>(std::max(0, spec.seeds));
  const std::size_t total = rows.size() * seeds;
  // Each run writes only its own slot, so the result does not depend on scheduling.
  std::vector<Summary> runs(total);
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mutex;
  std::exception_ptr failure;
  const auto worker = [&] {
    for (std::size_t k; (k = next++) < total;) {
      try {
        config::Scenario sc = base;
        sc.scheduler.policy.name = rows[k / seeds].policy;
        sc.utilisation_noise = rows[k / seeds].noise;
        sc.seed = base.seed + k % seeds;
        runs[k] = simulate(sc, policies, {false}).summary;
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        next = total;  // stop handing out work
      }
      const std::lock_guard lock(mutex);
      ++done;
      if (progress) progress(done, total);
    }
  };
  std::vector<std::thread> pool;
  const unsigned jobs = std::max(1u, spec.jobs);
  for (unsigned j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  for (std::size_t c = 0; c < rows.size(); ++c)
    rows[c].runs.assign(
        std::make_move_iterator(runs.begin() + static_cast<std::ptrdiff_t>(c * seeds)),
        std::make_move_iterator(runs.begin() + static_cast<std::ptrdiff_t>((c + 1) * seeds)));
  return rows;
}

}  // namespace fbsched::sim
