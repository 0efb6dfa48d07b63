// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <optional>
#include <utility>

#include "fbsched/sim/plant_sim.hpp"

namespace fbsched::sim {

namespace {

// The summary's figures, fed row by row in trace order: collect() feeds it
// from whole traces and simulate_streamed() as the rows are made, so both
// compute every sum in the same order and give the same bits.
class SummaryBuilder {
 public:
  explicit SummaryBuilder(const config::Scenario& sc)
      : sc_(sc),
        seconds_(
            std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(sc.duration - 1e-12)))),
        esum_(seconds_, 0.0),
        usum_(seconds_, 0.0),
        msum_(seconds_, 0.0),
        ecount_(seconds_, 0.0),
        ucount_(seconds_, 0.0),
        mcount_(seconds_, 0.0),
        misses_(sc.tasks.size(), std::vector<std::uint64_t>(seconds_, 0)),
        missed_before_(sc.tasks.size(), 0) {}

  void grid(Time t, double err) {
    // The plant's own trajectory, judged like the executor's samples (Executor::check_tracking):
    // a loop that no job samples any more (starved, or its task gone) is caught here.
    if (!over_ && !(std::isfinite(err) && err <= sc_.diverge_above)) over_ = std::pair{t, err};
    total_ += err;
    max_error_ = std::max(max_error_, err);
    esum_[second_of(t)] += err;
    ecount_[second_of(t)] += 1.0;
    ++n_;
  }

  void window(const Window& w) {
    // Weight by length so a short last window counts for what it is.
    const double len = static_cast<double>(w.t1 - w.t0);
    usum_[second_of(w.t0)] += w.busy_fraction * len;
    ucount_[second_of(w.t0)] += len;
    // Misses per second from the cumulative counts at each window's end.
    for (std::size_t i = 0; i < sc_.tasks.size(); ++i) {
      const std::uint64_t now = i < w.missed.size() ? w.missed[i] : missed_before_[i];
      misses_[i][second_of(w.t1 - 1)] += now - missed_before_[i];
      missed_before_[i] = now;
    }
  }

  void invocation(const Invocation& inv) {
    msum_[second_of(inv.t)] += inv.measured_utilisation;
    mcount_[second_of(inv.t)] += 1.0;
    ++invocations_;
    if (inv.outcome == Invocation::Outcome::no_answer) ++unanswered_;
    if (inv.outcome == Invocation::Outcome::no_answer ||
        inv.outcome == Invocation::Outcome::rejected) {
      ++fallbacks_;
      if (fallbacks_ == 1) fallback_first_ = kernel::to_seconds(inv.t);
      fallback_last_ = kernel::to_seconds(inv.t);
    }
  }

  [[nodiscard]] Summary finish(const ExecutorRecord& rec) const {
    Summary s;
    s.scenario = sc_.name;
    s.policy = sc_.scheduler.policy.name;
    s.noise = sc_.utilisation_noise;
    s.seed = sc_.seed;
    s.duration = sc_.duration;
    s.verdict = rec.verdict;
    s.reached =
        s.verdict.kind == Verdict::Kind::diverged ? kernel::to_seconds(rec.reached) : sc_.duration;
    if (over_ && s.verdict.kind != Verdict::Kind::diverged) {
      const double t = kernel::to_seconds(over_->first);
      std::string why;
      if (std::isfinite(over_->second)) {
        why = divergence_reason(t, over_->second, sc_.diverge_above) + " on the plant's trajectory";
      } else {
        char b[80];
        std::snprintf(b, sizeof b, "diverged at t = %.6f s: the plant's trajectory is not finite",
                      t);
        why = b;
      }
      s.verdict.mark(Verdict::Kind::diverged, t,
                     why + ", between the samples the control jobs took");
    }
    s.max_error = max_error_;
    s.mean_error = n_ > 0 ? total_ / static_cast<double>(n_) : 0.0;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < seconds_; ++i) {
      s.error_per_second.push_back(ecount_[i] > 0 ? esum_[i] / ecount_[i] : nan);
      s.actual_utilisation_per_second.push_back(ucount_[i] > 0 ? usum_[i] / ucount_[i] : nan);
      s.measured_utilisation_per_second.push_back(mcount_[i] > 0 ? msum_[i] / mcount_[i] : nan);
    }
    for (std::size_t i = 0; i < sc_.tasks.size(); ++i) {
      Summary::Task t{sc_.tasks[i].name, 0, 0, 0, misses_[i]};
      if (i < rec.totals.size()) {
        t.jobs = rec.totals[i].arrivals;
        t.completed = rec.totals[i].completed;
        t.deadline_misses = rec.totals[i].deadline_misses;
      }
      s.tasks.push_back(std::move(t));
    }
    s.invocations = invocations_;
    s.rejected_commands = rec.rejected;
    s.foreign_commands = rec.foreign;
    s.unanswered_reports = unanswered_;
    s.fallback_invocations = fallbacks_;
    s.fallback_first = fallback_first_;
    s.fallback_last = fallback_last_;
    return s;
  }

 private:
  [[nodiscard]] std::size_t second_of(Time t) const {
    return std::min(seconds_ - 1, static_cast<std::size_t>(t / 1'000'000'000));
  }

  const config::Scenario& sc_;
  std::size_t seconds_;
  std::vector<double> esum_, usum_, msum_, ecount_, ucount_, mcount_;
  std::vector<std::vector<std::uint64_t>> misses_;
  std::vector<std::uint64_t> missed_before_;
  double total_ = 0.0, max_error_ = 0.0;
  std::size_t n_ = 0;
  std::optional<std::pair<Time, double>> over_;  // the first grid point above the bound
  std::uint64_t invocations_ = 0, unanswered_ = 0, fallbacks_ = 0;
  double fallback_first_ = std::numeric_limits<double>::quiet_NaN();
  double fallback_last_ = std::numeric_limits<double>::quiet_NaN();
};

void name_columns(const config::Scenario& sc, bool fs_task, RunResult& r) {
  r.scenario = sc;
  for (const auto& l : sc.loops) r.loop_names.push_back(l.name);
  for (const auto& t : sc.tasks) r.task_names.push_back(t.name);
  if (fs_task) r.task_names.emplace_back("FS");
  for (std::size_t i : sc.control_tasks()) r.control_names.push_back(sc.tasks[i].name);
}

std::vector<double> initial_periods(const config::Scenario& sc) {
  std::vector<double> p0;
  for (std::size_t i : sc.control_tasks()) p0.push_back(sc.tasks[i].period);
  return p0;
}

// Grid points of the run: what every loop recorded, cut where a diverged run stopped
// (the plant may hold one point more).
std::size_t grid_points(std::size_t recorded, const ExecutorRecord& rec, Time grid_period) {
  if (rec.verdict.kind == Verdict::Kind::diverged && rec.reached > 0)
    return std::min(recorded,
                    static_cast<std::size_t>((rec.reached + grid_period - 1) / grid_period));
  return recorded;
}

}  // namespace

RunResult simulate(const config::Scenario& sc, const sched::PolicyRegistry& policies,
                   SimOptions opt) {
  LocalScheduler scheduler(policies, sc.scheduler.policy);
  PlantSim plant(sc);
  ExecutorSettings settings;
  settings.fs_task = scheduler.invoked();
  settings.log_jobs = opt.log_jobs;
  Executor ex(sc, plant, &scheduler, settings);
  ex.run();
  std::vector<std::vector<double>> grid;
  for (std::size_t l = 0; l < plant.loops(); ++l) grid.push_back(plant.recorded(l));
  return collect(sc, scheduler.invoked(), ex.record(), grid, plant.grid_period());
}

RunResult simulate_streamed(const config::Scenario& sc, const sched::PolicyRegistry& policies,
                            TraceSink& sink, SimOptions opt) {
  LocalScheduler scheduler(policies, sc.scheduler.policy);
  PlantSim plant(sc);
  Executor ex(sc, plant, &scheduler, {scheduler.invoked(), opt.log_jobs});
  RunResult r;
  name_columns(sc, scheduler.invoked(), r);
  SummaryBuilder summary(sc);
  const auto target = sc.make_target();
  const std::size_t loops = plant.loops();
  const Time period = plant.grid_period();
  std::vector<std::deque<double>> pending(loops);  // per loop, from grid point `next`
  std::size_t next = 0, invocations = 0, windows = 0;
  std::vector<double> pos(loops), ref(target->dimension());
  sink.begin(r);
  sink.period({0, initial_periods(sc)});

  // Hands over every row that is final: grid points before `grid_until`, every
  // invocation whose FS job completed (or all, at the end), every window, the job log.
  const auto drain = [&](std::size_t grid_until, bool end) {
    for (std::size_t l = 0; l < loops; ++l) {
      auto got = plant.take_recorded(l);
      pending[l].insert(pending[l].end(), got.begin(), got.end());
    }
    for (; next < grid_until; ++next) {
      const Time t = static_cast<Time>(next) * period;
      target->at(kernel::to_seconds(t), ref.data());
      for (std::size_t l = 0; l < loops; ++l) {
        pos[l] = pending[l].front();
        pending[l].pop_front();
      }
      const auto rf = std::span<const double>(ref).first(loops);
      const double err = tracking_error(pos, rf);
      sink.grid(t, pos, rf, err);
      summary.grid(t, err);
    }
    const auto& rec = ex.record();
    for (; invocations < rec.invocations.size(); ++invocations) {
      const Invocation& inv = rec.invocations[invocations];
      if (!end && inv.applied_at < 0) break;  // its FS job is still running
      sink.invocation(inv);
      if (inv.applied_at >= 0) sink.period({inv.applied_at, inv.periods});
      summary.invocation(inv);
    }
    for (; windows < rec.windows.size(); ++windows) {
      sink.window(rec.windows[windows]);
      summary.window(rec.windows[windows]);
    }
  };
  const auto recorded = [&] {
    std::size_t n = std::numeric_limits<std::size_t>::max();
    for (std::size_t l = 0; l < loops; ++l) n = std::min(n, next + pending[l].size());
    return loops == 0 ? 0 : n;
  };

  // One simulated second at a time; a grid point is final once virtual time has
  // passed it (a diverged run's end never cuts before the current time).
  constexpr Time kChunk = 1'000'000'000;
  for (Time t = kChunk; t < ex.end() && !ex.diverged(); t += kChunk) {
    ex.run_until(t);
    for (const auto& e : ex.take_job_log()) sink.job(e);
    drain(0, false);
    std::size_t until = recorded();
    while (until > next && static_cast<Time>(until - 1) * period >= ex.now()) --until;
    drain(until, false);
  }
  ex.finish();
  for (const auto& e : ex.record().jobs) sink.job(e);  // the rest of the log
  drain(0, true);
  drain(grid_points(recorded(), ex.record(), period), true);
  r.summary = summary.finish(ex.record());
  return r;
}

double tracking_error(std::span<const double> position,
                      std::span<const double> reference) noexcept {
  double e2 = 0.0;
  for (std::size_t l = 0; l < position.size() && l < reference.size(); ++l) {
    const double d = position[l] - reference[l];
    e2 += d * d;
  }
  return std::sqrt(e2);
}

RunResult collect(const config::Scenario& sc, bool fs_task, const ExecutorRecord& rec,
                  const std::vector<std::vector<double>>& grid_outputs, Time grid_period) {
  RunResult r;
  name_columns(sc, fs_task, r);

  std::size_t n = std::numeric_limits<std::size_t>::max();
  for (const auto& g : grid_outputs) n = std::min(n, g.size());
  if (grid_outputs.empty()) n = 0;
  n = grid_points(n, rec, grid_period);
  SummaryBuilder summary(sc);
  const auto target = sc.make_target();
  std::vector<double> ref(target->dimension()), pos(sc.loops.size());
  r.position = grid_outputs;
  for (auto& p : r.position) p.resize(n);
  r.reference.assign(sc.loops.size(), std::vector<double>(n));
  r.grid_t.resize(n);
  r.error.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Time t = static_cast<Time>(k) * grid_period;
    r.grid_t[k] = t;
    target->at(kernel::to_seconds(t), ref.data());
    for (std::size_t l = 0; l < sc.loops.size(); ++l) {
      r.reference[l][k] = ref[l];
      pos[l] = r.position[l][k];
    }
    r.error[k] = tracking_error(pos, std::span(ref).first(sc.loops.size()));
    summary.grid(t, r.error[k]);
  }
  r.invocations = rec.invocations;
  r.windows = rec.windows;
  r.jobs = rec.jobs;
  r.periods.push_back({0, initial_periods(sc)});
  for (const auto& inv : rec.invocations)
    if (inv.applied_at >= 0) r.periods.push_back({inv.applied_at, inv.periods});
  for (const auto& w : r.windows) summary.window(w);
  for (const auto& inv : r.invocations) summary.invocation(inv);
  r.summary = summary.finish(rec);
  return r;
}

}  // namespace fbsched::sim
