// SPDX-License-Identifier: Apache-2.0
// Issue 13, point 1: a run that stops tracking ends as diverged, where it
// diverged, and says so in its summary; a run that tracks is valid.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "fbsched/config/scenario.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/simulate.hpp"

using fbsched::config::Scenario;
using fbsched::sim::Verdict;

namespace {

Scenario paper() {
  return fbsched::config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                                        "deploy/scenarios/paper.yaml");
}

fbsched::sim::RunResult run(const Scenario& sc) {
  return fbsched::sim::simulate(sc, fbsched::sched::PolicyRegistry::builtin(), {false});
}

// The gain with its sign flipped: positive feedback,
// an unstable loop from the first jobs on.
Scenario destabilised() {
  Scenario sc = paper();
  for (auto& t : sc.tasks)
    if (t.kind == fbsched::config::TaskKind::control) t.pid.K = -0.96;
  return sc;
}

TEST(Verdict, ThePaperRunsAreValid) {
  for (const char* policy : {"open", "ideal", "ffs"}) {
    Scenario sc = paper();
    sc.scheduler.policy.name = policy;
    sc.utilisation_noise = 0.1;
    const auto r = run(sc);
    EXPECT_TRUE(r.summary.verdict.valid()) << policy << ": " << r.summary.verdict.reason;
    EXPECT_EQ(r.summary.reached, sc.duration);
    EXPECT_NE(fbsched::report::summary_json(r.summary).find("\"valid\": true"), std::string::npos);
  }
}

// The paper's open loop leaves the path by metres (16 m at 4 s, seed 1): a result, not a
// divergence, under the default bound; a bound below it makes it one.
TEST(Verdict, TheBoundIsTheScenarios) {
  Scenario sc = paper();
  sc.scheduler.policy.name = "open";
  EXPECT_TRUE(run(sc).summary.verdict.valid());
  sc.diverge_above = 1.0;
  const auto r = run(sc);
  ASSERT_EQ(r.summary.verdict.kind, Verdict::Kind::diverged);
  EXPECT_GT(r.summary.verdict.at, 2.0);  // open loop tracks until the overload
  EXPECT_LT(r.summary.verdict.at, 4.0);
  EXPECT_NE(r.summary.verdict.reason.find("above the bound 1 m (metrics.diverge_above)"),
            std::string::npos)
      << r.summary.verdict.reason;
}

// Control starved: from t = 1 s tau3 (above both control tasks) needs 8 ms every 5 ms, so tau1
// and tau2 never run again and no sample shows the robot leaving the path (1.9 m off at 4 s).
// The plant's trajectory does: the run is diverged where it first passed the bound, not valid
// (it was, with exit 0, before the grid was judged too).
TEST(Verdict, AStarvedLoopDivergesOnThePlantsTrajectory) {
  Scenario sc = paper();
  sc.scheduler.policy.name = "open";
  for (auto& t : sc.tasks)
    if (t.name == "tau3") t.exec.segments = {{0.0, 0.0010}, {1.0, 0.0080}};
  sc.diverge_above = 0.05;
  const auto r = run(sc);
  const auto& v = r.summary.verdict;
  ASSERT_EQ(v.kind, Verdict::Kind::diverged) << v.reason;
  EXPECT_DOUBLE_EQ(v.at, 1.674);
  EXPECT_EQ(v.reason,
            "diverged at t = 1.674000 s: tracking error 0.05006 m above the bound 0.05 m "
            "(metrics.diverge_above) on the plant's trajectory, between the samples the control "
            "jobs took");
  EXPECT_EQ(r.summary.reached, sc.duration);  // the run went on: its outputs cover all of it
  EXPECT_NEAR(r.summary.max_error, 1.897, 1e-3);
}

TEST(Verdict, AnUnstablePidEndsTheRunWhereItDiverged) {
  const Scenario sc = destabilised();
  const auto r = run(sc);
  const auto& v = r.summary.verdict;
  ASSERT_EQ(v.kind, Verdict::Kind::diverged);
  EXPECT_EQ(v.reason.rfind("diverged at t = ", 0), 0U) << v.reason;
  // It stops with the window it diverged in: nothing is simulated past it.
  EXPECT_GT(v.at, 0.0);
  EXPECT_LT(v.at, 1.0);
  EXPECT_GE(r.summary.reached, v.at);
  EXPECT_LE(r.summary.reached, v.at + sc.window);
  EXPECT_LT(r.summary.reached, sc.duration);
  ASSERT_FALSE(r.grid_t.empty());
  EXPECT_LE(r.grid_t.back(), fbsched::kernel::from_seconds(r.summary.reached));
  EXPECT_EQ(r.windows.size(),
            static_cast<std::size_t>(std::floor(r.summary.reached / sc.window + 1e-9)));
  for (const auto& inv : r.invocations) EXPECT_LT(inv.t, fbsched::kernel::from_seconds(4.0));
  const auto json = fbsched::report::summary_json(r.summary);
  EXPECT_NE(json.find("\"valid\": false"), std::string::npos);
  EXPECT_NE(json.find("\"kind\": \"diverged\""), std::string::npos);
}

TEST(Verdict, TheFirstDivergenceIsKept) {
  Verdict v;
  v.mark(Verdict::Kind::degraded, 1.0, "late");
  v.mark(Verdict::Kind::degraded, 2.0, "later");
  EXPECT_EQ(v.reason, "late");
  v.mark(Verdict::Kind::diverged, 3.0, "gone");
  EXPECT_EQ(v.kind, Verdict::Kind::diverged);
  EXPECT_EQ(v.at, 3.0);
  v.mark(Verdict::Kind::degraded, 4.0, "ignored");
  v.mark(Verdict::Kind::diverged, 5.0, "ignored");
  EXPECT_EQ(v.reason, "gone");
}

TEST(Verdict, TheBoundIsChecked) {
  const auto dir = std::filesystem::temp_directory_path() / "fbsched-verdict-test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "bad.yaml";
  for (const char* bad : {"0", "-1", ".nan", "1e12"}) {
    {
      std::ofstream out(path);
      out << "name: bad\nmetrics: {diverge_above: " << bad << "}\n"
          << "loops: []\ntasks: []\ntarget: {kind: arc}\n";
    }
    try {
      (void)fbsched::config::load_scenario(path);
      ADD_FAILURE() << "accepted diverge_above " << bad;
    } catch (const fbsched::config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("metrics.diverge_above"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
