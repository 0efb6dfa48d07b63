// SPDX-License-Identifier: Apache-2.0
// Policy ffs-online: Mamdani inference at every invocation.

#include "fbsched/fuzzy/online_policy.hpp"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <random>
#include <string>

#include "fbsched/fuzzy/table_gen.hpp"
#include "fbsched/sched/policies.hpp"
#include "test_support.hpp"

namespace fbsched::fuzzy {
namespace {

sched::PolicySpec online_spec(std::string design = {}) {
  sched::PolicySpec s;
  s.name = "ffs-online";
  s.h_max = {0.007, 0.007};
  s.design = std::move(design);
  return s;
}

TEST(FfsOnline, IsAddedToTheRegistryAndUsesThePaperDesignByDefault) {
  sched::PolicyRegistry registry = sched::PolicyRegistry::builtin();
  register_policies(registry);
  ASSERT_TRUE(registry.contains("ffs-online"));
  const auto policy = registry.create(online_spec());
  EXPECT_EQ(policy->name(), "ffs-online");
  EXPECT_TRUE(policy->invoked());
  EXPECT_FALSE(policy->needs_truth());
}

TEST(FfsOnline, LoadsTheDesignNamedInTheSpecIncludingFis) {
  sched::PolicyRegistry registry;
  register_policies(registry);
  EXPECT_NO_THROW((void)registry.create(online_spec(test::shipped("paper.fis").string())));
}

TEST(FfsOnline, BadDesignFileGivesAPolicyErrorNamingTheFile) {
  sched::PolicyRegistry registry;
  register_policies(registry);
  const std::string file = test::fixture("missing-rule.fll").string();
  try {
    (void)registry.create(online_spec(file));
    FAIL() << "bad design accepted";
  } catch (const sched::PolicyError& e) {
    EXPECT_EQ(std::string(e.what()),
              "policy ffs-online: " + file +
                  ": rule base incomplete: 24 rules, 25 term pairs, no rule for "
                  "(E is PB, EC is NB)");
  }
}

TEST(FfsOnline, FirstInvocationTakesTheChangeOfErrorAsZero) {
  FuzzyOnlinePolicy p(online_spec(), Design::paper());
  Design d = Design::paper();
  // U = 0.55: e = 0.3 -> E = 6 exactly, EC = 0: rule (PB, ZE) -> NM alone.
  // NM = (-7.47, -4.67, -1.87) cut at -7 has its centroid at -14798/3195.
  EXPECT_DOUBLE_EQ(p.rescale(test::obs(0.55)), 1.0 + d.evaluate(6, 0) / 14.0);
  EXPECT_NEAR(d.evaluate(6, 0), -14798.0 / 3195.0, 1e-4);
}

TEST(FfsOnline, ContinuousInputsAreNotQuantised) {
  FuzzyOnlinePolicy p(online_spec(), Design::paper());
  Design d = Design::paper();
  // e = -0.0125 sits between qe = 0 and qe = -1 (GE e = -0.25); the table would read qe = 0.
  const double eta = p.rescale(test::obs(0.85 + 0.0125));
  EXPECT_NEAR(eta, 1.0 + d.evaluate(-0.25, 0.0) / 14.0, 1e-12);
  EXPECT_GT(eta, 1.0 + d.evaluate(0.0, 0.0) / 14.0);
  EXPECT_LT(eta, 1.0 + d.evaluate(-1.0, 0.0) / 14.0);
}

TEST(FfsOnline, SaturatesBeyondTheInputUniverse) {
  FuzzyOnlinePolicy a(online_spec(), Design::paper());
  FuzzyOnlinePolicy b(online_spec(), Design::paper());
  // e = 0.85 (idle CPU) behaves as e = 0.3.
  EXPECT_DOUBLE_EQ(a.rescale(test::obs(0.0)), b.rescale(test::obs(0.55)));
}

TEST(FfsOnline, RescalesPeriodsCappedAtHmax) {
  FuzzyOnlinePolicy p(online_spec(), Design::paper());
  const std::array<double, 2> h{0.003, 0.0065};
  std::array<double, 2> next{};
  // Overload: e = -0.15 -> E = -3 (NS), EC = 0 -> PM alone (cut at 7),
  // eta = 1 + (14798/3195)/14.
  sched::Observation o = test::obs(1.0);
  o.periods = h;
  p.decide(o, next);
  EXPECT_NEAR(next[0], 0.003 * (1.0 + 14798.0 / 3195.0 / 14.0), 1e-8);
  EXPECT_DOUBLE_EQ(next[1], 0.007);
}

TEST(FfsOnline, QuantisedModeDecidesExactlyAsFfsWithTheGeneratedTable) {
  Design d = Design::paper();
  sched::FuzzyTablePolicy ffs(sched::PolicySpec{}, generate_table(d).table);
  FuzzyOnlinePolicy online(online_spec(), Design::paper(), OnlineInputs::quantised);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::uint64_t j = 0; j < 2000; ++j) {
    const sched::Observation obs = test::obs(u(rng), j);
    ASSERT_DOUBLE_EQ(online.rescale(obs), ffs.rescale(obs)) << "invocation " << j;
  }
}

TEST(FfsOnline, ResetForgetsThePreviousError) {
  FuzzyOnlinePolicy p(online_spec(), Design::paper());
  const double first = p.rescale(test::obs(0.7));
  (void)p.rescale(test::obs(0.95, 1));
  p.reset();
  EXPECT_DOUBLE_EQ(p.rescale(test::obs(0.7, 2)), first);
}

}  // namespace
}  // namespace fbsched::fuzzy
