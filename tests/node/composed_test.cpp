// SPDX-License-Identifier: Apache-2.0
// A composed run (all four nodes on one runtime over the in-process
// transport) computes exactly what the in-process runner computes.
#include "fbsched/nodes/composed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "fbsched/nodes/policies.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/sim/simulate.hpp"
#include "support.hpp"

namespace {

using namespace fbsched;

// Bit for bit, NaN included (the first invocation's actual utilisation).
bool same(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

void expect_same_run(const sim::RunResult& a, const sim::RunResult& b) {
  EXPECT_EQ(report::summary_json(a.summary), report::summary_json(b.summary));
  EXPECT_EQ(a.loop_names, b.loop_names);
  EXPECT_EQ(a.task_names, b.task_names);
  EXPECT_EQ(a.control_names, b.control_names);
  EXPECT_EQ(a.grid_t, b.grid_t);
  ASSERT_EQ(a.position.size(), b.position.size());
  for (std::size_t l = 0; l < a.position.size(); ++l) {
    EXPECT_TRUE(same(a.position[l], b.position[l])) << "position of loop " << l;
    EXPECT_TRUE(same(a.reference[l], b.reference[l])) << "reference of loop " << l;
  }
  EXPECT_TRUE(same(a.error, b.error));
  ASSERT_EQ(a.invocations.size(), b.invocations.size());
  for (std::size_t k = 0; k < a.invocations.size(); ++k) {
    const auto &x = a.invocations[k], &y = b.invocations[k];
    EXPECT_TRUE(x.seq == y.seq && x.t == y.t &&
                same(x.measured_utilisation, y.measured_utilisation) &&
                same(x.actual_utilisation, y.actual_utilisation) && same(x.periods, y.periods) &&
                x.outcome == y.outcome && x.applied_at == y.applied_at)
        << "invocation " << k;
  }
  ASSERT_EQ(a.windows.size(), b.windows.size());
  for (std::size_t k = 0; k < a.windows.size(); ++k) {
    const auto &x = a.windows[k], &y = b.windows[k];
    EXPECT_TRUE(x.t0 == y.t0 && x.t1 == y.t1 && same(x.busy_fraction, y.busy_fraction) &&
                x.missed == y.missed)
        << "window " << k;
  }
  ASSERT_EQ(a.periods.size(), b.periods.size());
  for (std::size_t k = 0; k < a.periods.size(); ++k)
    EXPECT_TRUE(a.periods[k].t == b.periods[k].t &&
                same(a.periods[k].periods, b.periods[k].periods))
        << "period change " << k;
  EXPECT_EQ(a.jobs, b.jobs);
}

class Composed : public ::testing::TestWithParam<std::pair<const char*, double>> {};

TEST_P(Composed, RunGivesExactlyTheSummaryAndTracesOfTheInProcessRunner) {
  auto sc = test::paper();
  sc.scheduler.policy.name = GetParam().first;
  sc.utilisation_noise = GetParam().second;
  const auto registry = nodes::policy_registry();
  const auto reference = sim::simulate(sc, registry);

  const auto composed = nodes::run_composed(sc, registry);

  ASSERT_TRUE(composed.report.all_completed());
  ASSERT_TRUE(composed.result.has_value());
  EXPECT_GT(reference.invocations.size() + reference.jobs.size(), 0u);
  expect_same_run(*composed.result, reference);
}

INSTANTIATE_TEST_SUITE_P(Paper, Composed,
                         ::testing::Values(std::pair{"ffs", 0.1}, std::pair{"ideal", 0.0},
                                           std::pair{"open", 0.0}),
                         [](const auto& p) {
                           return std::string(p.param.first) == "ffs" ? std::string("ffs_r0_1")
                                                                      : std::string(p.param.first);
                         });

TEST(ComposedRun, CompletesEveryNodeOfTheRun) {
  auto sc = test::paper();
  sc.duration = 0.5;
  sc.scheduler.policy.name = "ffs";

  const auto composed = nodes::run_composed(sc, nodes::policy_registry());

  std::vector<std::string> ids;
  for (const auto& n : composed.report.nodes) {
    ids.push_back(n.id);
    EXPECT_EQ(n.outcome, node::NodeOutcome::completed) << n.id << ": " << n.message;
  }
  EXPECT_EQ(ids, (std::vector<std::string>{"plant", "scheduler", "logger", "executor"}));
  ASSERT_TRUE(composed.result);
  EXPECT_EQ(composed.result->invocations.size(), 25u);
}

}  // namespace
