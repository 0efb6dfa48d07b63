// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fbsched/sim/plant_sim.hpp"

namespace fbsched::sim {

RunResult simulate(const config::Scenario& sc, const sched::PolicyRegistry& policies,
                   SimOptions opt) {
  LocalScheduler scheduler(policies, sc.scheduler.policy);
  PlantSim plant(sc);
  Executor ex(sc, plant, &scheduler, {scheduler.invoked(), opt.log_jobs});
  ex.run();
  std::vector<std::vector<double>> grid;
  for (std::size_t l = 0; l < plant.loops(); ++l) grid.push_back(plant.recorded(l));
  return collect(sc, scheduler.invoked(), ex.record(), grid, plant.grid_period());
}

RunResult collect(const config::Scenario& sc, bool fs_task, const ExecutorRecord& rec,
                  const std::vector<std::vector<double>>& grid_outputs, Time grid_period) {
  RunResult r;
  r.scenario = sc;
  for (const auto& l : sc.loops) r.loop_names.push_back(l.name);
  for (const auto& t : sc.tasks) r.task_names.push_back(t.name);
  if (fs_task) r.task_names.emplace_back("FS");
  for (std::size_t i : sc.control_tasks()) r.control_names.push_back(sc.tasks[i].name);

  std::size_t n = std::numeric_limits<std::size_t>::max();
  for (const auto& g : grid_outputs) n = std::min(n, g.size());
  if (grid_outputs.empty()) n = 0;
  // A run that diverged has its grid up to where it stopped (the plant may hold one point more).
  if (rec.verdict.kind == Verdict::Kind::diverged && rec.reached > 0)
    n = std::min(n, static_cast<std::size_t>((rec.reached + grid_period - 1) / grid_period));
  const auto target = sc.make_target();
  std::vector<double> ref(target->dimension());
  r.position = grid_outputs;
  for (auto& p : r.position) p.resize(n);
  r.reference.assign(sc.loops.size(), std::vector<double>(n));
  r.grid_t.resize(n);
  r.error.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Time t = static_cast<Time>(k) * grid_period;
    r.grid_t[k] = t;
    target->at(kernel::to_seconds(t), ref.data());
    double e2 = 0.0;
    for (std::size_t l = 0; l < sc.loops.size(); ++l) {
      r.reference[l][k] = ref[l];
      const double d = r.position[l][k] - ref[l];
      e2 += d * d;
    }
    r.error[k] = std::sqrt(e2);
  }
  r.invocations = rec.invocations;
  r.windows = rec.windows;
  r.jobs = rec.jobs;
  {
    std::vector<double> p0;
    for (std::size_t i : sc.control_tasks()) p0.push_back(sc.tasks[i].period);
    r.periods.push_back({0, std::move(p0)});
    for (const auto& inv : rec.invocations)
      if (inv.applied_at >= 0) r.periods.push_back({inv.applied_at, inv.periods});
  }

  Summary& s = r.summary;
  s.scenario = sc.name;
  s.policy = sc.scheduler.policy.name;
  s.noise = sc.utilisation_noise;
  s.seed = sc.seed;
  s.duration = sc.duration;
  s.verdict = rec.verdict;
  s.reached =
      s.verdict.kind == Verdict::Kind::diverged ? kernel::to_seconds(rec.reached) : sc.duration;
  const auto seconds =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(sc.duration - 1e-12)));
  std::vector<double> esum(seconds, 0.0), usum(seconds, 0.0), msum(seconds, 0.0);
  std::vector<double> ecount(seconds, 0.0), ucount(seconds, 0.0), mcount(seconds, 0.0);
  const auto second_of = [&](Time t) {
    return std::min(seconds - 1, static_cast<std::size_t>(t / 1'000'000'000));
  };
  double total = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    total += r.error[k];
    s.max_error = std::max(s.max_error, r.error[k]);
    esum[second_of(r.grid_t[k])] += r.error[k];
    ecount[second_of(r.grid_t[k])] += 1.0;
  }
  s.mean_error = n > 0 ? total / static_cast<double>(n) : 0.0;
  for (const auto& w : r.windows) {
    // Weight by length so a short last window counts for what it is.
    const double len = static_cast<double>(w.t1 - w.t0);
    usum[second_of(w.t0)] += w.busy_fraction * len;
    ucount[second_of(w.t0)] += len;
  }
  for (const auto& inv : r.invocations) {
    msum[second_of(inv.t)] += inv.measured_utilisation;
    mcount[second_of(inv.t)] += 1.0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < seconds; ++i) {
    s.error_per_second.push_back(ecount[i] > 0 ? esum[i] / ecount[i] : nan);
    s.actual_utilisation_per_second.push_back(ucount[i] > 0 ? usum[i] / ucount[i] : nan);
    s.measured_utilisation_per_second.push_back(mcount[i] > 0 ? msum[i] / mcount[i] : nan);
  }
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    Summary::Task t{sc.tasks[i].name, 0, 0, 0, std::vector<std::uint64_t>(seconds, 0)};
    if (i < rec.totals.size()) {
      t.jobs = rec.totals[i].arrivals;
      t.completed = rec.totals[i].completed;
      t.deadline_misses = rec.totals[i].deadline_misses;
    }
    // Misses per second from the cumulative counts at each window's end.
    std::uint64_t before = 0;
    for (const auto& w : rec.windows) {
      const std::uint64_t now = i < w.missed.size() ? w.missed[i] : before;
      t.misses_per_second[second_of(w.t1 - 1)] += now - before;
      before = now;
    }
    s.tasks.push_back(std::move(t));
  }
  s.invocations = r.invocations.size();
  s.rejected_commands = rec.rejected;
  s.foreign_commands = rec.foreign;
  for (const auto& inv : rec.invocations)
    if (inv.outcome == Invocation::Outcome::no_answer) ++s.unanswered_reports;
  return r;
}

}  // namespace fbsched::sim
