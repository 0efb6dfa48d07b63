// SPDX-License-Identifier: Apache-2.0
// The trace assembler: an executor's record rebuilt from pieces in any order.
#include "fbsched/sim/trace.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <filesystem>
#include <functional>
#include <random>
#include <vector>

#include "fbsched/sched/policy.hpp"
#include "fbsched/sim/plant_sim.hpp"

using namespace fbsched::sim;

namespace {

fbsched::config::Scenario paper(double duration) {
  auto sc = fbsched::config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                                           "deploy/scenarios/paper.yaml");
  sc.duration = duration;
  sc.utilisation_noise = 0.1;
  return sc;
}

// A run in this process: what the executor and the plant had at the end.
struct Direct {
  ExecutorRecord record;
  std::vector<std::vector<double>> grid;
};

Direct run_direct(const fbsched::config::Scenario& sc) {
  const auto reg = fbsched::sched::PolicyRegistry::builtin();
  LocalScheduler scheduler(reg, sc.scheduler.policy);
  PlantSim plant(sc);
  Executor ex(sc, plant, &scheduler, {true, true});
  ex.run();
  Direct d{ex.record(), {}};
  for (std::size_t l = 0; l < plant.loops(); ++l) d.grid.push_back(plant.recorded(l));
  return d;
}

// The pieces the executor and the plant publish, each as an add() call.
std::vector<std::function<void(TraceAssembler&)>> pieces(const Direct& d) {
  std::vector<std::function<void(TraceAssembler&)>> p;
  for (const auto& inv : d.record.invocations) p.emplace_back([inv](auto& a) { a.add(inv); });
  for (std::size_t k = 0; k < d.record.windows.size(); ++k) {
    WindowSample w{k, d.record.windows[k].busy_fraction, {}};
    for (auto m : d.record.windows[k].missed) w.tasks.push_back({0, 0, m});
    p.emplace_back([w](auto& a) { a.add(w); });
  }
  WindowSample totals{d.record.windows.size(), 0.0, {}};
  for (const auto& t : d.record.totals)
    totals.tasks.push_back({t.arrivals, t.completed, t.deadline_misses});
  p.emplace_back([totals](auto& a) { a.add(totals); });
  constexpr std::size_t kBatch = 100;
  for (std::size_t i = 0; i < d.record.jobs.size(); i += kBatch) {
    JobBatch b{i / kBatch, {}};
    b.events.assign(d.record.jobs.begin() + static_cast<std::ptrdiff_t>(i),
                    d.record.jobs.begin() +
                        static_cast<std::ptrdiff_t>(std::min(i + kBatch, d.record.jobs.size())));
    p.emplace_back([b](auto& a) { a.add(b); });
  }
  constexpr std::size_t kBlock = 128;
  for (std::size_t l = 0; l < d.grid.size(); ++l)
    for (std::size_t i = 0; i < d.grid[l].size(); i += kBlock) {
      GridBlock g{0, static_cast<std::uint32_t>(l), i, 1'000'000, {}};
      g.values.assign(
          d.grid[l].begin() + static_cast<std::ptrdiff_t>(i),
          d.grid[l].begin() + static_cast<std::ptrdiff_t>(std::min(i + kBlock, d.grid[l].size())));
      p.emplace_back([g](auto& a) { a.add(g); });
    }
  return p;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](double x, double y) { return same_bits(x, y); });
}

// Field by field, doubles by their bits (the first actual utilisation is NaN).
void expect_same(const ExecutorRecord& a, const ExecutorRecord& b) {
  ASSERT_EQ(a.invocations.size(), b.invocations.size());
  for (std::size_t i = 0; i < a.invocations.size(); ++i) {
    const auto &x = a.invocations[i], &y = b.invocations[i];
    EXPECT_EQ(x.seq, y.seq);
    EXPECT_EQ(x.t, y.t);
    EXPECT_TRUE(same_bits(x.measured_utilisation, y.measured_utilisation)) << i;
    EXPECT_TRUE(same_bits(x.actual_utilisation, y.actual_utilisation)) << i;
    EXPECT_TRUE(same_bits(x.periods, y.periods)) << i;
    EXPECT_EQ(x.outcome, y.outcome);
    EXPECT_EQ(x.applied_at, y.applied_at);
  }
  ASSERT_EQ(a.windows.size(), b.windows.size());
  for (std::size_t k = 0; k < a.windows.size(); ++k) {
    EXPECT_EQ(a.windows[k].t0, b.windows[k].t0);
    EXPECT_EQ(a.windows[k].t1, b.windows[k].t1);
    EXPECT_TRUE(same_bits(a.windows[k].busy_fraction, b.windows[k].busy_fraction)) << k;
    EXPECT_EQ(a.windows[k].missed, b.windows[k].missed);
  }
  EXPECT_EQ(a.jobs, b.jobs);
  ASSERT_EQ(a.totals.size(), b.totals.size());
  for (std::size_t i = 0; i < a.totals.size(); ++i) {
    EXPECT_EQ(a.totals[i].arrivals, b.totals[i].arrivals);
    EXPECT_EQ(a.totals[i].completed, b.totals[i].completed);
    EXPECT_EQ(a.totals[i].deadline_misses, b.totals[i].deadline_misses);
  }
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_EQ(a.foreign, b.foreign);
}

RunEnd run_end(const Direct& d) {
  return {d.record.invocations.size(),
          d.record.jobs.size(),
          d.record.rejected,
          d.record.foreign,
          d.record.verdict,
          0};
}

}  // namespace

TEST(TraceAssembler, ShuffledAndDuplicatedPiecesRebuildTheInProcessRecord) {
  const auto sc = paper(1.0);
  const Direct d = run_direct(sc);
  auto p = pieces(d);
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; i += 7) p.push_back(p[i]);  // resent pieces
  std::mt19937 rng(7);
  std::shuffle(p.begin(), p.end(), rng);
  TraceAssembler a(sc, true);

  for (const auto& add : p) add(a);
  const bool complete_before_end = a.complete();
  a.end(run_end(d));

  EXPECT_FALSE(complete_before_end);
  ASSERT_TRUE(a.complete()) << a.missing();
  expect_same(a.record(), d.record);
  EXPECT_EQ(a.grid(), d.grid);
  EXPECT_EQ(a.grid_period(), 1'000'000);
  EXPECT_EQ(a.progress(), fbsched::kernel::to_seconds(d.record.invocations.back().t));
  EXPECT_EQ(d.record.invocations.size(), 50u);
  EXPECT_EQ(d.record.windows.size(), 50u);
}

TEST(TraceAssembler, ResultEqualsTheInProcessSimulation) {
  const auto sc = paper(1.0);
  const Direct d = run_direct(sc);
  TraceAssembler a(sc, true);
  for (const auto& add : pieces(d)) add(a);
  a.end(run_end(d));

  const RunResult r = a.result();
  const RunResult s = simulate(sc, fbsched::sched::PolicyRegistry::builtin());

  EXPECT_TRUE(same_bits(r.summary.mean_error, s.summary.mean_error));
  EXPECT_TRUE(same_bits(r.summary.max_error, s.summary.max_error));
  EXPECT_TRUE(same_bits(r.error, s.error));
  EXPECT_EQ(r.jobs, s.jobs);
  EXPECT_EQ(r.periods.size(), s.periods.size());
  EXPECT_EQ(r.task_names, s.task_names);
}

TEST(TraceAssembler, EveryMissingPieceKeepsTheRunIncomplete) {
  const auto sc = paper(0.2);
  const Direct d = run_direct(sc);
  const auto p = pieces(d);

  for (std::size_t skip = 0; skip < p.size(); ++skip) {
    TraceAssembler a(sc, true);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (i != skip) p[i](a);
    a.end(run_end(d));
    EXPECT_FALSE(a.complete()) << "without piece " << skip << ":" << a.missing();
  }
}

TEST(TraceAssembler, MissingNamesEachGapLikeTheLogger) {
  const auto sc = paper(0.01);  // 10 grid points, 1 window
  TraceAssembler a(sc, true);
  const GridBlock block{0, 0, 0, 1'000'000, {0.1, 0.2, 0.3, 0.4}};
  a.add(block);
  a.add(block);                                           // a duplicate counts once
  a.add(GridBlock{0, 1, 8, 1'000'000, {1.0, 2.0, 3.0}});  // the last point is past the grid
  Invocation inv;
  inv.seq = 0;
  a.add(inv);
  inv.seq = 2;
  a.add(inv);
  a.add(JobBatch{0, {{0, 0, 0, fbsched::kernel::EventKind::arrival}, {0, 1, 0, {}}}});
  a.add(JobBatch{0, {{0, 0, 0, fbsched::kernel::EventKind::arrival}}});  // seen: ignored
  a.add(WindowSample{1, 0.0, {}});
  a.end({3, 5, 0, 0, {}, 0});

  EXPECT_TRUE(a.ended());
  EXPECT_FALSE(a.complete());
  EXPECT_EQ(a.missing(),
            " grid[0] 4/10 grid[1] 2/10, invocations 2/3 (first missing 1), job events 2/5 in 1 "
            "batches (first missing 1), windows 1/2");
}

TEST(TraceAssembler, NothingIsCompleteBeforeTheEndIsAnnounced) {
  const auto sc = paper(0.01);
  const TraceAssembler a(sc, false);

  EXPECT_FALSE(a.ended());
  EXPECT_FALSE(a.complete());
  EXPECT_EQ(a.progress(), 0.0);
  EXPECT_EQ(a.missing(),
            " grid[0] 0/10 grid[1] 0/10, invocations 0/0, job events 0/0, windows 0/2");
}
