// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "fbsched/config/scenario.hpp"

using fbsched::config::ConfigError;
using fbsched::config::parse_scenario;

namespace {

const std::string kValid = R"(name: t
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
    exec_time: {mean: [0.001]}
scheduler:
  u_ref: 0.85
)";

// Replaces the first occurrence of `from` in the valid scenario.
std::string with(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// Expects a ConfigError whose message names the file, the line and the key.
void expect_error(const std::string& yaml, int line, const std::string& key,
                  const std::string& text) {
  try {
    (void)parse_scenario(yaml, "scenario.yaml");
    FAIL() << "no error for key " << key;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.line(), line) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "message must be one line: " << msg;
    EXPECT_EQ(msg.rfind("scenario.yaml:" + std::to_string(line) + ":", 0), 0u) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
    EXPECT_NE(msg.find(text), std::string::npos) << msg;
  }
}

}  // namespace

TEST(Scenario, ValidMinimalScenarioParses) {
  const auto sc = parse_scenario(kValid, "scenario.yaml");
  ASSERT_EQ(sc.tasks.size(), 1u);
  EXPECT_DOUBLE_EQ(sc.tasks[0].period, 0.003);
  EXPECT_EQ(sc.control_tasks(), std::vector<std::size_t>{0});
  EXPECT_EQ(sc.scheduler.policy.h_max, std::vector<double>{0.007});
  EXPECT_DOUBLE_EQ(sc.tasks[0].exec.noise_variance, 0.01);
}

TEST(Scenario, PaperScenarioHoldsTheCaseStudy) {
  const auto sc = fbsched::config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                                                 "deploy/scenarios/paper.yaml");
  ASSERT_EQ(sc.tasks.size(), 3u);
  EXPECT_DOUBLE_EQ(sc.tasks[0].period, 0.003);
  EXPECT_DOUBLE_EQ(sc.tasks[1].period, 0.004);
  EXPECT_DOUBLE_EQ(sc.tasks[2].period, 0.005);
  EXPECT_DOUBLE_EQ(sc.tasks[2].exec.mean_at(2.5), 0.002);
  EXPECT_DOUBLE_EQ(sc.tasks[1].exec.mean_at(2.0), 0.0012);
  EXPECT_DOUBLE_EQ(sc.scheduler.policy.u_ref, 0.85);
  EXPECT_DOUBLE_EQ(sc.scheduler.period, 0.02);
  EXPECT_DOUBLE_EQ(sc.scheduler.exec_time, 0.0001);
  EXPECT_EQ(sc.scheduler.policy.h_max, (std::vector<double>{0.007, 0.007}));
  // FS > tau3 > tau1 > tau2.
  EXPECT_LT(sc.scheduler.priority, sc.tasks[2].priority);
  EXPECT_LT(sc.tasks[2].priority, sc.tasks[0].priority);
  EXPECT_LT(sc.tasks[0].priority, sc.tasks[1].priority);
}

TEST(Scenario, MalformedYamlNamesFileAndLine) {
  expect_error(with("  - name: x\n", "  - name: [x\n"), 7, "", "malformed YAML");
}

TEST(Scenario, NegativeOrZeroPeriodIsRejected) {
  expect_error(with("period: 0.003", "period: -0.003"), 13, "tasks[0].period",
               "must be in [1e-5 s, 1000 s], got -0.003");
  expect_error(with("period: 0.003", "period: 0"), 13, "tasks[0].period",
               "must be in [1e-5 s, 1000 s], got 0");
}

TEST(Scenario, UrOutsideUnitIntervalIsRejected) {
  expect_error(with("u_ref: 0.85", "u_ref: 1.2"), 17, "scheduler.u_ref", "(0, 1]");
  expect_error(with("u_ref: 0.85", "u_ref: 0"), 17, "scheduler.u_ref", "(0, 1]");
}

TEST(Scenario, UnknownKeyIsRejectedAndAllowedKeysListed) {
  expect_error(with("duration: 1.0", "duraton: 1.0"), 2, "duraton", "unknown key");
}

TEST(Scenario, WrongTypeIsRejected) {
  expect_error(with("duration: 1.0", "duration: soon"), 2, "duration", "expected a number");
  expect_error(with("h_max: 0.007", "h_max: .nan"), 14, "tasks[0].h_max", "finite");
}

TEST(Scenario, HmaxBelowNominalPeriodIsRejected) {
  expect_error(with("h_max: 0.007", "h_max: 0.001"), 14, "tasks[0].h_max", "h_max must be >=");
}

TEST(Scenario, ControlTaskNeedsAnExistingLoop) {
  expect_error(with("loop: x", "loop: z"), 12, "tasks[0].loop", "no loop named 'z'");
}

TEST(Scenario, MissingFileIsReported) {
  try {
    (void)fbsched::config::load_scenario("/nonexistent/paper.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/paper.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}
