// SPDX-License-Identifier: Apache-2.0
// Issue 15 point 5: fcu (Lu et al. 2002), elastic (Buttazzo et al. 1998) and
// fbff (Cervin et al. 2002). Each has a decision computed by hand, its
// settings checked, and its utilisation band on the paper's profile pinned.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fbsched/config/scenario.hpp"
#include "fbsched/sched/classic.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/simulate.hpp"

using namespace fbsched::sched;

namespace {

PolicyRegistry registry() {
  auto r = PolicyRegistry::builtin();
  register_classic_policies(r);
  return r;
}

PolicySpec spec(const std::string& name) {
  PolicySpec s;
  s.name = name;
  s.u_ref = 0.85;
  s.h_max = {0.007, 0.007};
  s.h_nominal = {0.003, 0.004};
  return s;
}

struct Obs {
  std::array<double, 2> periods{0.003, 0.004};
  std::array<double, 2> exec{0.001, 0.001};
  Observation make(double u, double load = 0.0) const {
    Observation o;
    o.measured_utilisation = u;
    o.periods = periods;
    o.exec_times = exec;
    o.load_utilisation = load;
    return o;
  }
};

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::filesystem::path& paper_path() {
  static const std::filesystem::path p =
      std::filesystem::path(FBSCHED_SOURCE_DIR) / "deploy/scenarios/paper.yaml";
  return p;
}

fbsched::config::Scenario variant(const std::string& from, const std::string& to) {
  std::string text = read_text(paper_path());
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return fbsched::config::parse_scenario(text, "variant.yaml", paper_path().parent_path());
}

}  // namespace

// --- the estimate ------------------------------------------------------------

TEST(ExecEstimate, FirstMeasurementThenForgettingFactorAndZeroMeansNoJob) {
  ExecEstimate e(0.5);
  EXPECT_FALSE(e.ready(2));
  const std::array<double, 2> a{0.0012, 0.0}, b{0.0006, 0.0004}, c{0.0, 0.0008};
  e.update(a, 2);
  EXPECT_FALSE(e.ready(2));  // task 2 completed no job
  EXPECT_DOUBLE_EQ(e.at(0), 0.0012);
  e.update(b, 2);
  EXPECT_TRUE(e.ready(2));
  EXPECT_DOUBLE_EQ(e.at(0), 0.5 * 0.0012 + 0.5 * 0.0006);  // 0.9 ms
  EXPECT_DOUBLE_EQ(e.at(1), 0.0004);
  e.update(c, 2);
  EXPECT_DOUBLE_EQ(e.at(0), 0.0009);  // no job: kept
  EXPECT_DOUBLE_EQ(e.at(1), 0.0006);
  e.reset();
  EXPECT_FALSE(e.ready(2));
}

// --- fcu -----------------------------------------------------------------------

TEST(FcuPolicy, HandComputedDecisions) {
  PolicySpec s = spec("fcu");
  s.fcu_kp = 0.2;
  s.fcu_ki = 0.5;
  FcuPolicy p(s);
  Obs o;
  std::array<double, 2> next{};
  // c^ = (1, 1) ms: B^ = 1/3 + 1/4 = 0.583333; e = 0.85 - 0.95 = -0.1, ec(0) = 0:
  // dB = 0.5 * -0.1 = -0.05, B = 0.533333, eta = 0.583333 / 0.533333 = 1.09375.
  p.decide(o.make(0.95), next);
  EXPECT_DOUBLE_EQ(next[0], 0.003 * 1.09375);  // 3.28125 ms
  EXPECT_DOUBLE_EQ(next[1], 0.004 * 1.09375);  // 4.375 ms
  // Next: periods 3.28125 / 4.375 ms, c^ still 1 ms, B^ = 0.304762 + 0.228571 = 0.533333;
  // e = -0.05, ec = +0.05: dB = 0.2 * 0.05 + 0.5 * -0.05 = -0.015, eta = 0.533333 / 0.518333.
  o.periods = next;
  p.decide(o.make(0.90), next);
  const double b = 0.001 / 0.00328125 + 0.001 / 0.004375;
  EXPECT_DOUBLE_EQ(next[0], 0.00328125 * (b / (b - 0.015)));
  EXPECT_NEAR(next[0], 0.00337620, 1e-8);
  // Asking for no utilisation at all: h_max.
  FcuPolicy q(s);
  o.periods = {0.003, 0.004};
  q.decide(o.make(0.85 + 2.0), next);  // e = -2: dB = -1 > B^
  EXPECT_DOUBLE_EQ(next[0], 0.007);
  EXPECT_DOUBLE_EQ(next[1], 0.007);
}

TEST(FcuPolicy, WithoutMeasurementsBUsesTheMeasuredUtilisation) {
  PolicySpec s = spec("fcu");
  s.fcu_ki = 0.5;
  FcuPolicy p(s);
  Obs o;
  o.exec = {0.0, 0.0};
  std::array<double, 2> next{};
  // B^ = U = 0.75; e = 0.1: dB = 0.05, eta = 0.75 / 0.8 = 0.9375.
  p.decide(o.make(0.75), next);
  EXPECT_DOUBLE_EQ(next[0], 0.003 * 0.9375);
  EXPECT_DOUBLE_EQ(next[1], 0.004 * 0.9375);
}

// --- elastic -------------------------------------------------------------------

TEST(ElasticPolicy, HandComputedCompression) {
  Obs o;
  std::array<double, 2> next{};
  {
    // c^ = (1, 1) ms at h = (3, 4) ms: control 0.583333, U = 0.9: others 0.316667,
    // U_d = 0.533333, U_0 = 0.583333: excess 0.05 shared equally (e = 1, 1):
    // U = (0.308333, 0.225): h = (3.243243, 4.444444) ms.
    ElasticPolicy p(spec("elastic"));
    p.decide(o.make(0.9), next);
    EXPECT_NEAR(next[0], 0.001 / (1.0 / 3.0 - 0.025), 1e-15);
    EXPECT_NEAR(next[1], 0.001 / 0.225, 1e-15);  // 4.444 ms
  }
  {
    // e = (2, 1): U = (1/3 - 0.05 * 2/3, 1/4 - 0.05 / 3) = (0.3, 0.233333):
    // h = (3.333333, 4.285714) ms.
    PolicySpec s = spec("elastic");
    s.elastic = {2.0, 1.0};
    ElasticPolicy p(s);
    p.decide(o.make(0.9), next);
    EXPECT_NEAR(next[0], 0.001 / 0.3, 1e-15);
    EXPECT_NEAR(next[1], 0.001 / (0.25 - 0.05 / 3.0), 1e-15);
  }
  {
    // U = 1.0, h_max2 = 4.5 ms: others 0.416667, U_d = 0.433333, excess 0.15:
    // U2 = 0.25 - 0.075 = 0.175 < U2,min = 1/4.5 = 0.222222, so task 2 is fixed at
    // h_max2 and task 1 takes the rest: U1 = 0.433333 - 0.222222 = 0.211111, h1 = 4.736842 ms.
    PolicySpec s = spec("elastic");
    s.h_max = {0.007, 0.0045};
    ElasticPolicy p(s);
    p.decide(o.make(1.0), next);
    EXPECT_NEAR(next[0], 0.001 / (0.85 - (1.0 - 0.001 / 0.003 - 0.001 / 0.004) - 0.001 / 0.0045),
                1e-15);
    EXPECT_NEAR(next[0], 0.004736842, 1e-9);
    EXPECT_DOUBLE_EQ(next[1], 0.0045);
  }
  {
    ElasticPolicy p(spec("elastic"));
    // Under-loaded: the nominal periods, never shorter.
    p.decide(o.make(0.6), next);
    EXPECT_DOUBLE_EQ(next[0], 0.003);
    EXPECT_DOUBLE_EQ(next[1], 0.004);
    // Infeasible even at h_max: others 1.4 - 0.583333 = 0.816667, U_d = 0.033333 is
    // below U_min = 2/7: every period at h_max.
    p.decide(o.make(1.4), next);
    EXPECT_DOUBLE_EQ(next[0], 0.007);
    EXPECT_DOUBLE_EQ(next[1], 0.007);
  }
  {
    // A rigid task (e = 0) keeps its nominal utilisation; the other absorbs the excess.
    PolicySpec s = spec("elastic");
    s.elastic = {0.0, 1.0};
    ElasticPolicy p(s);
    p.decide(o.make(0.9), next);
    EXPECT_NEAR(next[0], 0.003, 1e-15);
    EXPECT_NEAR(next[1], 0.001 / (0.25 - 0.05), 1e-15);  // 5 ms
  }
  {
    ElasticPolicy p(spec("elastic"));
    o.exec = {0.0, 0.001};  // task 1 not measured yet: hold
    o.periods = {0.0031, 0.0041};
    p.decide(o.make(0.99), next);
    EXPECT_DOUBLE_EQ(next[0], 0.0031);
    EXPECT_DOUBLE_EQ(next[1], 0.0041);
  }
}

// --- fbff ----------------------------------------------------------------------

TEST(FbffPolicy, HandComputedFeedbackAndFeedforward) {
  FbffPolicy p(spec("fbff"));
  Obs o;
  o.exec = {0.0012, 0.0004};
  std::array<double, 2> next{};
  // U_nom = 1.2/3 + 0.4/4 = 0.5; the load announces 0.4: U_sp = 0.45, factor 10/9:
  // h = (3.333333, 4.444444) ms, whatever Û says.
  p.decide(o.make(0.3, 0.4), next);
  EXPECT_NEAR(next[0], 0.003 * 0.5 / 0.45, 1e-15);
  EXPECT_NEAR(next[1], 0.004 * 0.5 / 0.45, 1e-15);
  // A mode change of the load to 0.2 is fed forward at once: U_sp = 0.65,
  // factor 0.769231: h = (2.307692, 3.076923) ms.
  p.decide(o.make(0.99, 0.2), next);
  EXPECT_NEAR(next[0], 0.003 * 0.5 / 0.65, 1e-15);
  // Feedback: tau1 measures 0.6 ms: c^1 = 0.5 * 1.2 + 0.5 * 0.6 = 0.9 ms,
  // U_nom = 0.3 + 0.1 = 0.4, factor 0.4 / 0.65.
  o.exec = {0.0006, 0.0};
  p.decide(o.make(0.5, 0.2), next);
  EXPECT_NEAR(next[0], 0.003 * 0.4 / 0.65, 1e-15);
  EXPECT_NEAR(next[1], 0.004 * 0.4 / 0.65, 1e-15);
  // Over-full: the load alone exceeds U_R: h_max; and never above h_max.
  p.decide(o.make(0.5, 0.9), next);
  EXPECT_DOUBLE_EQ(next[0], 0.007);
  p.decide(o.make(0.5, 0.84), next);
  EXPECT_DOUBLE_EQ(next[0], 0.007);
  EXPECT_DOUBLE_EQ(next[1], 0.007);
}

// --- the registry and the settings ------------------------------------------------

TEST(ClassicPolicies, RegisteredAndCheckedByTheRegistry) {
  const auto reg = registry();
  for (const char* n : {"fcu", "elastic", "fbff"}) {
    EXPECT_TRUE(reg.contains(n)) << n;
    auto p = reg.create(spec(n));
    EXPECT_EQ(p->name(), n);
    EXPECT_TRUE(p->invoked());
    EXPECT_FALSE(p->needs_truth());
  }
  PolicySpec bad = spec("fbff");
  bad.h_nominal.clear();
  EXPECT_THROW((void)reg.create(bad), PolicyError);
  bad = spec("elastic");
  bad.exec_lambda = 1.0;
  EXPECT_THROW((void)reg.create(bad), PolicyError);
  bad = spec("elastic");
  bad.elastic = {1.0};
  EXPECT_THROW((void)reg.create(bad), PolicyError);
}

TEST(ClassicPolicies, ScenarioKeysAreReadAndChecked) {
  const auto sc = fbsched::config::load_scenario(paper_path());
  const auto& p = sc.scheduler.policy;
  EXPECT_DOUBLE_EQ(p.fcu_kp, 0.0);
  EXPECT_DOUBLE_EQ(p.fcu_ki, 0.75);
  EXPECT_DOUBLE_EQ(p.exec_lambda, 0.5);
  EXPECT_EQ(p.elastic, (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(p.h_nominal, (std::vector<double>{0.003, 0.004}));
  const auto v = variant("fcu: {kp: 0.0, ki: 0.75}", "fcu: {kp: 0.25, ki: 0.75}");
  EXPECT_DOUBLE_EQ(v.scheduler.policy.fcu_kp, 0.25);
  EXPECT_DOUBLE_EQ(v.scheduler.policy.fcu_ki, 0.75);
  using fbsched::config::ConfigError;
  for (const auto& [from, to] : std::initializer_list<std::pair<const char*, const char*>>{
           {"fcu: {kp: 0.0, ki: 0.75}", "fcu: {kp: 0.0, ki: 0}"},
           {"fcu: {kp: 0.0, ki: 0.75}", "fcu: {kp: -1, ki: 0.5}"},
           {"fcu: {kp: 0.0, ki: 0.75}", "fcu: {kp: 0.0, kd: 0.5}"},
           {"coefficients: [1, 1]", "coefficients: [1]"},
           {"coefficients: [1, 1]", "coefficients: [1, -2]"},
           {"exec_lambda: 0.5", "exec_lambda: 1"}}) {
    try {
      (void)variant(from, to);
      ADD_FAILURE() << to;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("variant.yaml:"), std::string::npos) << e.what();
    }
  }
}

// --- U_R held on the paper's profile, no measurement noise -----------------------

namespace {
fbsched::sim::RunResult run_policy(const std::string& name, std::uint64_t seed = 1) {
  auto sc = fbsched::config::load_scenario(paper_path());
  sc.scheduler.policy.name = name;
  sc.utilisation_noise = 0.0;
  sc.seed = seed;
  return fbsched::sim::simulate(sc, registry(), {false});
}
}  // namespace

// The stated bands (docs/policies.md): over seeds 1-10, no measurement noise,
// the actual utilisation of every second from 1 s on within U_R +- band. In
// 0-1 s (the load is 50 %, and each policy starts from the nominal periods)
// only an upper bound holds: elastic never samples faster than nominal.
TEST(ClassicPolicies, HoldUrWithinTheirBandsOnThePaperProfileWithoutNoise) {
  struct Band {
    const char* policy;
    double band;
    double worst;  // the largest deviation measured, pinned
  };
  for (const Band b : {Band{"fcu", 0.05, 0.040848906}, Band{"elastic", 0.02, 0.018371333},
                       Band{"fbff", 0.03, 0.025489121}}) {
    double worst = 0.0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const auto r = run_policy(b.policy, seed);
      const auto& u = r.summary.actual_utilisation_per_second;
      ASSERT_EQ(u.size(), 4u);
      EXPECT_LE(u[0], 0.85 + b.band) << b.policy << " seed " << seed;
      for (std::size_t s = 1; s < 4; ++s) {
        EXPECT_NEAR(u[s], 0.85, b.band) << b.policy << " seed " << seed << " second " << s;
        worst = std::max(worst, std::abs(u[s] - 0.85));
      }
    }
    EXPECT_NEAR(worst, b.worst, 1e-9) << b.policy;  // docs/policies.md
  }
}
