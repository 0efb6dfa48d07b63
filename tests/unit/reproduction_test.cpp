// SPDX-License-Identifier: Apache-2.0
// The paper's claims (§5), on the shipped paper scenario with fixed seeds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fbsched/config/scenario.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/simulate.hpp"

using fbsched::sim::Summary;

namespace {

fbsched::config::Scenario paper() {
  return fbsched::config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                                        "deploy/scenarios/paper.yaml");
}

Summary run(const std::string& policy, double r, std::uint64_t seed) {
  auto sc = paper();
  sc.scheduler.policy.name = policy;
  sc.utilisation_noise = r;
  sc.seed = seed;
  return fbsched::sim::simulate(sc, fbsched::sched::PolicyRegistry::builtin(), {false}).summary;
}

double late_error(const Summary& s) {
  return (s.error_per_second[2] + s.error_per_second[3]) / 2.0;
}

constexpr std::uint64_t kSeeds = 5;

}  // namespace

TEST(Reproduction, OpenLoopLosesTrackAfterTwoSecondsAndTau2MissesDeadlines) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Summary open = run("open", 0.0, seed), ideal = run("ideal", 0.0, seed);
    EXPECT_GE(late_error(open), 10.0 * late_error(ideal)) << "seed " << seed;
    // Before the overload it tracks as well as anything (0-2 s below 1 mm).
    EXPECT_LT(open.error_per_second[0], 1e-3);
    EXPECT_LT(open.error_per_second[1], 1e-3);
    // 2-3 s is 110 % load: tau2, the lowest priority, misses most deadlines
    // (more than half of the 250 invocations that arrive in that second).
    const auto& tau2 = open.tasks[1];
    ASSERT_EQ(tau2.name, "tau2");
    EXPECT_GT(tau2.misses_per_second[2], 125u) << "seed " << seed;
    EXPECT_DOUBLE_EQ(open.actual_utilisation_per_second[2], 1.0);
  }
}

TEST(Reproduction, IdealMeanErrorIsNearThePapers051mm) {
  double sum = 0.0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const double e = run("ideal", 0.0, seed).mean_error;
    // Each seed within 10 % of the paper's 0.51 mm (fbsched gives 0.50-0.51 mm).
    EXPECT_NEAR(e, 0.51e-3, 0.051e-3) << "seed " << seed;
    sum += e;
  }
  EXPECT_NEAR(sum / kSeeds, 0.506e-3, 0.005e-3);
}

TEST(Reproduction, FfsStaysWithin1_3TimesIdealForNoiseUpTo0_1) {
  for (double r : {0.0, 0.05, 0.1})
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      const double ffs = run("ffs", r, seed).mean_error, ideal = run("ideal", 0.0, seed).mean_error;
      EXPECT_LE(ffs, 1.3 * ideal) << "r=" << r << " seed " << seed;
    }
}

TEST(Reproduction, IdealHoldsActualUtilisationAtUrFromOneToFourSeconds) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Summary s = run("ideal", 0.0, seed);
    for (std::size_t sec = 1; sec < 4; ++sec)
      EXPECT_NEAR(s.actual_utilisation_per_second[sec], 0.85, 0.03)
          << "seed " << seed << " second " << sec;
  }
}

TEST(Reproduction, SameSeedGivesBitIdenticalOutputs) {
  auto sc = paper();
  sc.utilisation_noise = 0.1;
  const auto reg = fbsched::sched::PolicyRegistry::builtin();
  const auto dir =
      std::filesystem::temp_directory_path() / ("fbsched-repro-" + std::to_string(::getpid()));
  const auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  fbsched::report::write_outputs(fbsched::sim::simulate(sc, reg), dir / "a");
  fbsched::report::write_outputs(fbsched::sim::simulate(sc, reg), dir / "b");
  sc.seed += 1;
  fbsched::report::write_outputs(fbsched::sim::simulate(sc, reg), dir / "c");
  for (const char* f : {"trajectory.csv", "scheduler.csv", "periods.csv", "utilisation.csv",
                        "jobs.csv", "summary.json"}) {
    // summary.json: all but its provenance (when and where), docs/outputs.md.
    const std::string a(fbsched::report::comparable_summary(read(dir / "a" / f)));
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, fbsched::report::comparable_summary(read(dir / "b" / f))) << f;
  }
  EXPECT_NE(read(dir / "a" / "trajectory.csv"), read(dir / "c" / "trajectory.csv"));
  std::filesystem::remove_all(dir);
}
