// SPDX-License-Identifier: Apache-2.0
// The sweep: policies x noise x seeds, in threads, equal to runs one by one.
#include "fbsched/sim/sweep.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "fbsched/report/outputs.hpp"

using namespace fbsched::sim;

namespace {

fbsched::config::Scenario paper() {
  auto sc = fbsched::config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                                           "deploy/scenarios/paper.yaml");
  sc.duration = 0.5;
  return sc;
}

}  // namespace

TEST(Sweep, OpenAndIdealRunOnceAtNoiseZeroAndTheOthersAtEveryNoiseLevel) {
  const SweepSpec spec{{"open", "ffs", "ideal"}, {0.0, 0.1}, 3, 1};

  const auto cells = sweep_cells(spec);

  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[0].policy, "open");
  EXPECT_EQ(cells[0].noise, 0.0);
  EXPECT_EQ(cells[1].policy, "ffs");
  EXPECT_EQ(cells[1].noise, 0.0);
  EXPECT_EQ(cells[2].policy, "ffs");
  EXPECT_EQ(cells[2].noise, 0.1);
  EXPECT_EQ(cells[3].policy, "ideal");
  EXPECT_EQ(cells[3].noise, 0.0);
}

TEST(Sweep, EachRunEqualsTheSameRunSimulatedAlone) {
  const auto base = paper();
  const auto reg = fbsched::sched::PolicyRegistry::builtin();
  const SweepSpec spec{{"open", "ffs"}, {0.0, 0.1}, 2, 2};

  const auto rows = sweep(base, reg, spec);

  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) {
    ASSERT_EQ(row.runs.size(), 2u) << row.policy;
    for (std::size_t s = 0; s < row.runs.size(); ++s) {
      auto sc = base;
      sc.scheduler.policy.name = row.policy;
      sc.utilisation_noise = row.noise;
      sc.seed = base.seed + s;
      const auto alone = simulate(sc, reg, {false}).summary;
      EXPECT_EQ(fbsched::report::summary_json(row.runs[s]), fbsched::report::summary_json(alone))
          << row.policy << " r=" << row.noise << " seed " << sc.seed;
      EXPECT_EQ(row.runs[s].seed, base.seed + s);
    }
  }
}

TEST(Sweep, TheNumberOfThreadsChangesNothing) {
  const auto base = paper();
  const auto reg = fbsched::sched::PolicyRegistry::builtin();

  const auto one = sweep(base, reg, {{"ideal", "ffs"}, {0.05}, 3, 1});
  const auto four = sweep(base, reg, {{"ideal", "ffs"}, {0.05}, 3, 4});

  ASSERT_EQ(one.size(), four.size());
  for (std::size_t c = 0; c < one.size(); ++c) {
    EXPECT_EQ(one[c].policy, four[c].policy);
    EXPECT_EQ(one[c].noise, four[c].noise);
    ASSERT_EQ(one[c].runs.size(), 3u);
    for (std::size_t s = 0; s < 3; ++s)
      EXPECT_EQ(fbsched::report::summary_json(one[c].runs[s]),
                fbsched::report::summary_json(four[c].runs[s]));
  }
}

TEST(Sweep, ProgressCountsEveryRunUpToTheTotal) {
  const auto base = paper();
  const auto reg = fbsched::sched::PolicyRegistry::builtin();
  std::vector<std::size_t> seen;
  std::size_t total_seen = 0;

  (void)sweep(base, reg, {{"open", "ffs"}, {0.0, 0.2}, 2, 2},
              [&](std::size_t done, std::size_t total) {
                seen.push_back(done);
                total_seen = total;
              });

  EXPECT_EQ(total_seen, 6u);
  EXPECT_EQ(seen, (std::vector<std::size_t>{1, 2, 3, 4, 5, 6}));
}

TEST(Sweep, AnUnknownPolicyFailsTheSweepWithItsError) {
  const auto base = paper();
  const auto reg = fbsched::sched::PolicyRegistry::builtin();

  EXPECT_THROW((void)sweep(base, reg, {{"ffs", "no-such-policy"}, {0.0}, 2, 2}),
               fbsched::sched::PolicyError);
}
