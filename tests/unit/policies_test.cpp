// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sched/policies.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "fbsched/config/scenario.hpp"
#include "fbsched/sim/simulate.hpp"

using namespace fbsched::sched;

namespace {

// Table 2 of Xia et al. (2008), transcribed independently of the shipped file.
constexpr std::array<std::array<int, 13>, 13> kPaperTable2{{
    {6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 5, 5, 5},
    {6, 6, 6, 6, 5, 5, 5, 4, 4, 4, 3, 3, 3},
    {6, 6, 6, 6, 5, 5, 5, 4, 3, 3, 2, 2, 2},
    {6, 6, 6, 6, 5, 5, 5, 4, 3, 2, 2, 1, 0},
    {5, 4, 4, 4, 3, 3, 3, 3, 2, 2, 1, 0, -1},
    {5, 4, 3, 3, 2, 2, 2, 2, 2, 1, 0, 0, -1},
    {5, 4, 3, 2, 2, 1, 0, 0, 0, 0, -1, -1, -2},
    {4, 3, 2, 2, 2, 1, 0, -1, -1, -1, -2, -2, -3},
    {3, 2, 2, 1, 1, 1, 0, -1, -1, -1, -2, -3, -4},
    {2, 2, 1, 0, 0, 0, 0, -1, -1, -2, -3, -4, -5},
    {2, 1, 0, -1, -2, -2, -2, -2, -2, -3, -3, -4, -5},
    {1, 0, 0, -1, -2, -3, -3, -3, -3, -4, -4, -4, -5},
    {0, -1, -1, -2, -3, -4, -5, -5, -5, -6, -6, -6, -6},
}};

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("fbsched-test-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(FuzzyTable, ShippedTable2EqualsThePaperInAll169Cells) {
  const LookupTable t = LookupTable::paper();
  int checked = 0;
  for (int e = -6; e <= 6; ++e)
    for (int ec = -6; ec <= 6; ++ec) {
      EXPECT_EQ(t.at(e, ec),
                kPaperTable2[static_cast<std::size_t>(e + 6)][static_cast<std::size_t>(ec + 6)])
          << "e=" << e << " ec=" << ec;
      ++checked;
    }
  EXPECT_EQ(checked, 169);
}

TEST(FuzzyTable, SaveThenLoadRoundTrips) {
  const LookupTable t = LookupTable::paper();
  const auto p = std::filesystem::temp_directory_path() /
                 ("fbsched-roundtrip-table-" + std::to_string(::getpid()) + ".txt");
  t.save(p, "round trip");
  EXPECT_EQ(LookupTable::load(p), t);
  std::filesystem::remove(p);
}

TEST(FuzzyTable, WrongShapeOrValuesAreRejectedWithTheLine) {
  const auto short_row = temp_file("short.txt", "# c\n1 2 3\n");
  try {
    (void)LookupTable::load(short_row);
    FAIL() << "expected TableError";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find(short_row.string() + ":2:"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("3 columns"), std::string::npos) << e.what();
  }
  std::string twelve;
  for (int r = 0; r < 12; ++r) twelve += "0 0 0 0 0 0 0 0 0 0 0 0 0\n";
  EXPECT_THROW((void)LookupTable::load(temp_file("rows.txt", twelve)), TableError);
  EXPECT_THROW((void)LookupTable::load(
                   temp_file("range.txt", "9" + twelve.substr(1) + twelve.substr(0, 26))),
               TableError);
  EXPECT_THROW(
      (void)LookupTable::load(temp_file("word.txt", "x" + twelve.substr(1) + twelve.substr(0, 26))),
      TableError);
  EXPECT_THROW((void)LookupTable::load("/nonexistent/table.txt"), TableError);
}

TEST(Quantise, SaturatesBeyondTheUniverse) {
  EXPECT_EQ(quantise(0.3, 20, 6), 6);
  EXPECT_EQ(quantise(0.31, 20, 6), 6);
  EXPECT_EQ(quantise(5.0, 20, 6), 6);
  EXPECT_EQ(quantise(-0.3, 20, 6), -6);
  EXPECT_EQ(quantise(-1e9, 20, 6), -6);
  EXPECT_EQ(quantise(0.2749, 20, 6), 5);
}

TEST(Quantise, RoundsHalfAwayFromZeroAtThe0025Boundaries) {
  EXPECT_EQ(quantise(0.025, 20, 6), 1);
  EXPECT_EQ(quantise(-0.025, 20, 6), -1);
  EXPECT_EQ(quantise(0.0249999, 20, 6), 0);
  EXPECT_EQ(quantise(-0.0249999, 20, 6), 0);
  EXPECT_EQ(quantise(0.075, 20, 6), 2);
  EXPECT_EQ(quantise(0.0, 20, 6), 0);
  EXPECT_EQ(quantise(std::nan(""), 20, 6), 0);
}

TEST(FuzzyTablePolicy, ComputesEtaFromErrorAndChangeOfError) {
  PolicySpec spec;
  spec.h_max = {0.007, 0.007};
  FuzzyTablePolicy p(spec, LookupTable::paper());
  const std::array<double, 2> h{0.003, 0.004};
  Observation obs;
  obs.periods = h;
  // e = 0.85 - 1.0 = -0.15 -> qe = -3; first call ec = 0 -> T[-3][0] = 5.
  obs.measured_utilisation = 1.0;
  EXPECT_NEAR(p.rescale(obs), 1.0 + 5.0 / 14.0, 1e-15);
  // e = 0.85 - 0.9 = -0.05 -> qe = -1; ec = 0.1 -> qec = 2 -> T[-1][2] = 2.
  obs.measured_utilisation = 0.9;
  EXPECT_NEAR(p.rescale(obs), 1.0 + 2.0 / 14.0, 1e-15);
}

TEST(RescalingPolicy, PeriodsNeverExceedHmax) {
  PolicySpec spec;
  spec.h_max = {0.007, 0.005};
  FuzzyTablePolicy p(spec, LookupTable::paper());
  const std::array<double, 2> h{0.006, 0.004};
  std::array<double, 2> next{};
  Observation obs;
  obs.periods = h;
  obs.measured_utilisation = 1.0;  // overload: eta > 1
  p.decide(obs, next);
  EXPECT_DOUBLE_EQ(next[0], 0.007);
  EXPECT_DOUBLE_EQ(next[1], 0.005);
}

TEST(IdealPolicy, ImplementsEquation4) {
  PolicySpec spec;
  spec.u_ref = 0.85;
  spec.h_max = {1.0, 1.0};
  IdealPolicy p(spec);
  const std::array<double, 2> h{0.003, 0.004};
  Truth truth{{0.0012, 0.0012}, 0.4};
  Observation obs;
  obs.periods = h;
  obs.truth = &truth;
  const double control = 0.0012 / 0.003 + 0.0012 / 0.004;  // 0.7
  EXPECT_NEAR(p.rescale(obs), control / (0.85 - 0.4), 1e-15);
  truth.others_utilisation = 0.9;  // no room left: stretch to h_max
  std::array<double, 2> next{};
  p.decide(obs, next);
  EXPECT_DOUBLE_EQ(next[0], 1.0);
}

TEST(PolicyRegistry, UnknownPolicyNamesTheKnownOnes) {
  const auto reg = PolicyRegistry::builtin();
  PolicySpec spec;
  spec.name = "bogus";
  try {
    (void)reg.create(spec);
    FAIL();
  } catch (const PolicyError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown policy 'bogus'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("ffs, ideal, open"), std::string::npos) << e.what();
  }
}

// Ideal scheduling with exact knowledge: after one invocation the measured
// utilisation is U_R, to rounding, for as long as the execution times hold.
TEST(IdealPolicy, ReachesUrAfterOneInvocationWithoutNoise) {
  auto sc = fbsched::config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                                           "deploy/scenarios/paper.yaml");
  sc.scheduler.policy.name = "ideal";
  sc.utilisation_noise = 0.0;
  for (auto& t : sc.tasks) {
    t.exec.noise_variance = 0.0;
    t.h_max = 1.0;
  }
  sc.scheduler.policy.h_max = {1.0, 1.0};
  const auto r = fbsched::sim::simulate(sc, PolicyRegistry::builtin(), {false});
  ASSERT_GE(r.invocations.size(), 50u);
  EXPECT_GT(std::abs(r.invocations[0].measured_utilisation - 0.85), 0.1);  // starts far away
  // Invocations 1..49 lie in 0-1 s, where Table 3's averages are constant.
  for (std::size_t j = 1; j < 50; ++j)
    EXPECT_NEAR(r.invocations[j].measured_utilisation, 0.85, 1e-9) << "invocation " << j;
}
