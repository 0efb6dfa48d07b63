// SPDX-License-Identifier: Apache-2.0
// Issue 10, command checks: h_min from the scenario, and the bound schedulers.
#include "fbsched/sim/acceptance.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "fbsched/config/scenario.hpp"

namespace {

using fbsched::sim::AcceptanceSettings;
using fbsched::sim::Command;
using fbsched::sim::CommandAcceptance;

const std::string kScenario = R"(name: t
duration: 1.0
plant:
  transfer_function: {num: [1000], den: [0.5, 1, 0]}
loops:
  - name: x
target:
  waypoints: [{t: 0, p: [0]}, {t: 1, p: [1]}]
tasks:
  - name: c
    kind: control
    loop: x
    period: 0.003
    h_max: 0.007
    exec_time: {times: [0, 0.5, 0.7], mean: [0.0012, 0.0008, 0.001]}
scheduler:
  u_ref: 0.85
)";

CommandAcceptance accepting(std::vector<std::string> bound = {}) {
  AcceptanceSettings s;
  s.h_min = {0.0006, 0.0004};
  s.bound = std::move(bound);
  return CommandAcceptance({0.007, 0.007}, s);
}

}  // namespace

TEST(HMin, DefaultsToTheSmallestMeanExecutionTime) {
  const auto sc = fbsched::config::parse_scenario(kScenario, "scenario.yaml");
  EXPECT_DOUBLE_EQ(sc.tasks[0].h_min, 0.0008);
}

TEST(HMin, TheCaseStudyDefaultsAreTable3sSmallestMeans) {
  const auto sc = fbsched::config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                                                 "deploy/scenarios/paper.yaml");
  EXPECT_DOUBLE_EQ(sc.tasks[0].h_min, 0.0006);  // tau1: 0.6 ms in 0-1 s
  EXPECT_DOUBLE_EQ(sc.tasks[1].h_min, 0.0004);  // tau2: 0.4 ms in 0-2 s
}

TEST(HMin, IsReadAndChecked) {
  std::string yaml = kScenario;
  yaml.replace(yaml.find("    h_max"), 0, "    h_min: 0.002\n");
  EXPECT_DOUBLE_EQ(fbsched::config::parse_scenario(yaml, "s.yaml").tasks[0].h_min, 0.002);
  std::string bad = kScenario;
  bad.replace(bad.find("    h_max"), 0, "    h_min: 0.004\n");
  try {
    (void)fbsched::config::parse_scenario(bad, "s.yaml");
    FAIL() << "h_min above the period accepted";
  } catch (const fbsched::config::ConfigError& e) {
    EXPECT_EQ(e.line(), 14) << e.what();
    EXPECT_NE(std::string(e.what()).find("h_min must be > 0 and at most the nominal period"),
              std::string::npos)
        << e.what();
  }
}

TEST(Acceptance, APeriodBelowHMinIsRejectedAndSaysWhy) {
  auto a = accepting();
  const auto why = a.offer(Command{3, {0.0005, 0.004}, "scheduler"}, 3);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "period 0 (0.0005 s) is below h_min (0.0006 s)");
  EXPECT_FALSE(a.offer(Command{3, {0.0006, 0.0004}, "scheduler"}, 3));  // at the bound: fine
  EXPECT_EQ(a.rejected(), 1u);
}

TEST(Acceptance, OnlyABoundSchedulerIsObeyed) {
  auto a = accepting({"scheduler", "standby"});
  EXPECT_FALSE(a.offer(Command{3, {0.004, 0.005}, "scheduler"}, 3));
  EXPECT_FALSE(a.offer(Command{3, {0.004, 0.005}, "standby"}, 3));
  const auto why = a.offer(Command{3, {0.004, 0.005}, "rogue"}, 3);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why,
            "its sender 'rogue' is not a scheduler this executor is bound to (scheduler, standby)");
  EXPECT_EQ(a.rejected(), 1u);
}

TEST(Acceptance, WithNoneBoundAnySenderIsJudgedOnItsValues) {
  auto a = accepting();
  EXPECT_FALSE(a.offer(Command{3, {0.004, 0.005}, "anyone"}, 3));
  EXPECT_EQ(a.rejected(), 0u);
}
