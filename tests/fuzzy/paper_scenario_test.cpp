// SPDX-License-Identifier: Apache-2.0
// ffs-online against ffs (with the generated table) on the paper scenario.
//
// Why they differ at all: ffs quantises e and ec to steps of 0.05 and rounds
// the output to steps of 1/14, so small errors (|e| < 0.025) give eta = 1 and
// every decision is one of 169 values; ffs-online feeds GE*e and GEC*ec
// unrounded and uses the raw centroid. Both use the same rules and the same
// membership functions, so when fed the quantised inputs and rounded the
// online controller must reproduce ffs exactly, which the first test checks.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "fbsched/config/scenario.hpp"
#include "fbsched/fuzzy/online_policy.hpp"
#include "fbsched/fuzzy/table_gen.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/simulate.hpp"

namespace fbsched::fuzzy {
namespace {

class PaperScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    table_file_ = new std::filesystem::path(
        std::filesystem::temp_directory_path() /
        ("fbsched-fuzzy-scenario-table-" + std::to_string(::getpid()) + ".txt"));
    Design d = Design::paper();
    generate_table(d).table.save(*table_file_, "generated for paper_scenario_test");
  }
  static void TearDownTestSuite() {
    std::filesystem::remove(*table_file_);
    delete table_file_;
  }

  static sim::Summary run(const std::string& policy, double noise = 0.0) {
    config::Scenario sc = config::load_scenario(FBSCHED_PAPER_SCENARIO);
    sc.utilisation_noise = noise;
    sc.scheduler.policy.name = policy;
    sc.scheduler.policy.table = table_file_->string();
    sched::PolicyRegistry reg = sched::PolicyRegistry::builtin();
    register_policies(reg);
    reg.add("ffs-online-quantised", [](const sched::PolicySpec& s) {
      return std::make_unique<FuzzyOnlinePolicy>(s, Design::paper(), OnlineInputs::quantised);
    });
    sim::SimOptions opt;
    opt.log_jobs = false;
    return sim::simulate(sc, reg, opt).summary;
  }

  static inline std::filesystem::path* table_file_ = nullptr;
};

TEST_F(PaperScenario, QuantisedOnlineInferenceReproducesFfsWithTheGeneratedTableExactly) {
  const sim::Summary table = run("ffs", 0.1);
  const sim::Summary online = run("ffs-online-quantised", 0.1);
  EXPECT_EQ(online.invocations, 200u);
  EXPECT_EQ(online.mean_error, table.mean_error);
  EXPECT_EQ(online.max_error, table.max_error);
  EXPECT_EQ(online.actual_utilisation_per_second, table.actual_utilisation_per_second);
  ASSERT_EQ(online.tasks.size(), table.tasks.size());
  for (std::size_t i = 0; i < table.tasks.size(); ++i) {
    EXPECT_EQ(online.tasks[i].jobs, table.tasks[i].jobs) << table.tasks[i].name;
    EXPECT_EQ(online.tasks[i].deadline_misses, table.tasks[i].deadline_misses);
  }
}

// Measured on seed 1: mean ERR 0.5081 (ffs) vs 0.5059 mm (ffs-online) at
// r = 0, 0.5078 vs 0.5025 mm at r = 0.1; over seeds 1-5 and r = 0, 0.1, 0.2
// the largest gap was 0.017 mm (docs/fuzzy.md). The bounds leave room for
// changes in the simulation model, not for a different controller.
TEST_F(PaperScenario, ContinuousOnlineInferenceTracksAsFfsWithinTwoPercent) {
  for (const double noise : {0.0, 0.1}) {
    const sim::Summary table = run("ffs", noise);
    const sim::Summary online = run("ffs-online", noise);
    EXPECT_EQ(online.invocations, 200u);
    EXPECT_LT(std::abs(online.mean_error - table.mean_error), 0.02 * table.mean_error)
        << "r=" << noise << " ffs " << table.mean_error << " ffs-online " << online.mean_error;
    ASSERT_EQ(online.actual_utilisation_per_second.size(), 4u);
    for (std::size_t s = 0; s < 4; ++s)
      EXPECT_NEAR(online.actual_utilisation_per_second[s], table.actual_utilisation_per_second[s],
                  0.03)
          << "r=" << noise << " second " << s;
  }
}

// Without noise both settle below U_R = 0.85: Table 1 maps (E, EC) = (ZE, ZE)
// and (PS, ZE) to ZE, so 0 < e <= 0.15 with ec = 0 leaves the periods alone
// (the paper's "decrease periods slowly"), with or without a table.
TEST_F(PaperScenario, BothFuzzySchedulersHoldUtilisationBelowTheSetPointWithoutNoise) {
  for (const char* policy : {"ffs", "ffs-online"}) {
    const sim::Summary s = run(policy, 0.0);
    for (const double u : s.actual_utilisation_per_second) {
      EXPECT_LT(u, 0.85) << policy;
      EXPECT_GT(u, 0.70) << policy;
    }
  }
}

}  // namespace
}  // namespace fbsched::fuzzy
