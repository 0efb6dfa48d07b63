// SPDX-License-Identifier: Apache-2.0
// Issue 15, points 2-3: the PID's and the kernel's modelling choices as scenario
// options (pid.initial, pid.h, scheduler.first_ec, scheduling.set_period). Each
// option's effect on seed 1 is pinned exactly, and the explicit defaults
// reproduce the shipped scenario's outputs byte for byte. The r = 0.2 figures
// docs/results.md publishes, with the default h_min, are pinned too.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/core/pid.hpp"
#include "fbsched/kernel/kernel.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/sched/classic.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/simulate.hpp"

using fbsched::config::Scenario;
using fbsched::core::PidInitial;
using fbsched::core::PidPeriod;
using fbsched::kernel::SetPeriod;
using fbsched::sched::FirstEc;

namespace {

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

Scenario paper() {
  return fbsched::config::load_scenario(paper_path());
}

// paper.yaml with `from` replaced by `to` (exactly once), parsed from the same directory.
Scenario variant(const std::string& from, const std::string& to) {
  std::string text = read_text(paper_path());
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return fbsched::config::parse_scenario(text, "variant.yaml", paper_path().parent_path());
}

fbsched::sim::RunResult run(Scenario sc, const std::string& policy, double r, std::uint64_t seed,
                            bool log_jobs = false) {
  sc.scheduler.policy.name = policy;
  sc.utilisation_noise = r;
  sc.seed = seed;
  // The built-in policies and the classic ones (fcu, elastic, fbff), as `fbsched` has them.
  static const fbsched::sched::PolicyRegistry reg = [] {
    auto all = fbsched::sched::PolicyRegistry::builtin();
    fbsched::sched::register_classic_policies(all);
    return all;
  }();
  return fbsched::sim::simulate(sc, reg, {log_jobs});
}

std::string g10(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Mean tracking error of seed 1 [m], as %.10g text: ideal r = 0 and ffs r = 0.1.
struct Seed1 {
  std::string ideal, ffs;
};
Seed1 seed1(const Scenario& sc) {
  return {g10(run(sc, "ideal", 0.0, 1).summary.mean_error),
          g10(run(sc, "ffs", 0.1, 1).summary.mean_error)};
}

constexpr const char* kPid = "derivative: error}";
constexpr const char* kSched = "scheduling: fixed-priority";
constexpr const char* kFs = "  priority: 0\n";

}  // namespace

// --- The PID's initial derivative state ----------------------------------

TEST(PidInitialState, BumplessMakesTheFirstDerivativeTermZero) {
  for (const auto on :
       {fbsched::core::DerivativeOn::error, fbsched::core::DerivativeOn::measurement}) {
    fbsched::core::Pid zero({.K = 2.0, .Ti = 0.0, .Td = 0.1, .N = 10.0, .derivative = on});
    fbsched::core::Pid bumpless({.K = 2.0,
                                 .Ti = 0.0,
                                 .Td = 0.1,
                                 .N = 10.0,
                                 .derivative = on,
                                 .initial = PidInitial::bumpless});
    // h = 0.01: a_d = 0.1 / 0.2 = 0.5, b_d = 10 * 2 * 0.1 / 0.2 = 10.
    // r = 1, y = 0.25: P = 2 * 0.75 = 1.5.
    const double u0 = zero.step(1.0, 0.25, 0.01);
    EXPECT_DOUBLE_EQ(bumpless.step(1.0, 0.25, 0.01), 1.5);
    EXPECT_DOUBLE_EQ(bumpless.derivative(), 0.0);
    // zero: D = 10 * (e - 0) = 7.5 on the error, 10 * (0 - y) = -2.5 on the measurement.
    EXPECT_DOUBLE_EQ(u0, on == fbsched::core::DerivativeOn::error ? 9.0 : -1.0);
    // Second step, y = 0.5: both differentiate the same increment from then on.
    bumpless.step(1.0, 0.5, 0.01);
    // D = 0.5 * 0 + 10 * (-0.25) for either signal (e: 0.75 -> 0.5; y_old - y = 0.25 - 0.5).
    EXPECT_DOUBLE_EQ(bumpless.derivative(), -2.5);
    // reset() starts bumpless again.
    bumpless.reset();
    EXPECT_DOUBLE_EQ(bumpless.step(1.0, 0.25, 0.01), 1.5);
  }
}

// --- The kernel's set_period rule ----------------------------------------

namespace {
struct Fixed final : fbsched::kernel::Hooks {
  fbsched::kernel::Time c = 1;
  std::vector<fbsched::kernel::Time> arrivals;
  std::function<void(fbsched::kernel::Time)> on_fin;
  fbsched::kernel::Time on_arrival(std::size_t, std::uint64_t, fbsched::kernel::Time t) override {
    arrivals.push_back(t);
    return c;
  }
  void on_start(std::size_t, const fbsched::kernel::Job&, fbsched::kernel::Time) override {}
  void on_finish(std::size_t, const fbsched::kernel::Job&, fbsched::kernel::Time t) override {
    if (on_fin) on_fin(t);
  }
};

std::vector<fbsched::kernel::Time> arrivals(SetPeriod rule, fbsched::kernel::Time new_period) {
  Fixed h;
  fbsched::kernel::Kernel k({{"A", 0, 10, 0}}, fbsched::kernel::Scheduling::fixed_priority, h,
                            rule);
  bool done = false;
  // At t = 1 (the first job's completion) the period changes; arrival 10 is scheduled.
  h.on_fin = [&](fbsched::kernel::Time) {
    if (!done) k.set_period(0, new_period);
    done = true;
  };
  k.run_until(30);
  return h.arrivals;
}
}  // namespace

TEST(KernelSetPeriod, KeepReleaseKeepsTheScheduledArrival) {
  using V = std::vector<fbsched::kernel::Time>;
  EXPECT_EQ(arrivals(SetPeriod::keep_release, 4), (V{0, 10, 14, 18, 22, 26}));
  EXPECT_EQ(arrivals(SetPeriod::keep_release, 15), (V{0, 10, 25}));
}

TEST(KernelSetPeriod, RetimeMovesItToLastArrivalPlusNewPeriodOrNow) {
  using V = std::vector<fbsched::kernel::Time>;
  // Last arrival 0: next at 0 + 4 = 4, then every 4.
  EXPECT_EQ(arrivals(SetPeriod::retime, 4), (V{0, 4, 8, 12, 16, 20, 24, 28}));
  EXPECT_EQ(arrivals(SetPeriod::retime, 15), (V{0, 15}));
  Fixed h;
  fbsched::kernel::Kernel k({{"A", 0, 10, 0}}, fbsched::kernel::Scheduling::fixed_priority, h,
                            SetPeriod::retime);
  bool done = false;
  h.c = 1;
  h.on_fin = [&](fbsched::kernel::Time) {
    if (!done) k.set_period(0, 3);
    done = true;
  };
  // Change at t = 1 to 3 with the last arrival at 0: next at 0 + 3 = 3.
  k.run_until(8);
  EXPECT_EQ(h.arrivals, (V{0, 3, 6}));
  Fixed h2;
  fbsched::kernel::Kernel k2({{"A", 0, 10, 0}}, fbsched::kernel::Scheduling::fixed_priority, h2,
                             SetPeriod::retime);
  h2.c = 5;
  done = false;
  h2.on_fin = [&](fbsched::kernel::Time) {
    if (!done) k2.set_period(0, 2);
    done = true;
  };
  // First job finishes at 5; 0 + 2 = 2 has passed: the next arrival is at 5, then 7, 9.
  k2.run_until(10);
  EXPECT_EQ(h2.arrivals, (V{0, 5, 7, 9}));
}

TEST(KernelSetPeriod, RetimeBeforeTheFirstArrivalKeepsTheOffset) {
  Fixed h;
  fbsched::kernel::Kernel k({{"A", 0, 10, 5}}, fbsched::kernel::Scheduling::fixed_priority, h,
                            SetPeriod::retime);
  k.set_period(0, 3);
  k.run_until(12);
  EXPECT_EQ(h.arrivals, (std::vector<fbsched::kernel::Time>{5, 8, 11}));
}

// --- The fuzzy scheduler's first ec --------------------------------------

TEST(FirstEc, ErrorUsesE0AsTheFirstChangeInBothFuzzyPolicies) {
  using namespace fbsched::sched;
  const double periods[] = {0.003, 0.004};
  double next[2];
  Observation obs;
  obs.measured_utilisation = 0.65;  // e = 0.2: q(20 * 0.2) = 4
  obs.periods = periods;
  const auto first_eta = [&](FirstEc f) {
    PolicySpec spec;
    spec.h_max = {1.0, 1.0};
    spec.first_ec = f;
    FuzzyTablePolicy p(spec, LookupTable::paper());
    p.decide(obs, next);
    return next[0];
  };
  const double grf = PolicySpec{}.grf;
  const auto& t = LookupTable::paper();
  EXPECT_DOUBLE_EQ(first_eta(FirstEc::zero), (1.0 + grf * t.at(4, 0)) * periods[0]);
  EXPECT_DOUBLE_EQ(first_eta(FirstEc::error), (1.0 + grf * t.at(4, 4)) * periods[0]);
  EXPECT_NE(t.at(4, 0), t.at(4, 4));
  // The helper the policies share (ffs-online in src/fuzzy uses it too).
  PolicySpec s;
  EXPECT_DOUBLE_EQ(error_change(s, 0.2, false, 0.0), 0.0);
  s.first_ec = FirstEc::error;
  EXPECT_DOUBLE_EQ(error_change(s, 0.2, false, 0.0), 0.2);
  EXPECT_DOUBLE_EQ(error_change(s, 0.2, true, 0.5), 0.2 - 0.5);
}

// --- Scenario keys ---------------------------------------------------------

TEST(ScenarioChoices, DefaultsAreTodaysBehaviour) {
  const Scenario sc = paper();
  EXPECT_EQ(sc.set_period, SetPeriod::keep_release);
  EXPECT_EQ(sc.scheduler.policy.first_ec, FirstEc::zero);
  for (const auto& t : sc.tasks) {
    EXPECT_EQ(t.pid.initial, PidInitial::zero);
    EXPECT_EQ(t.pid.h, PidPeriod::assigned);
  }
}

TEST(ScenarioChoices, KeysAreReadAndChecked) {
  EXPECT_EQ(variant(kPid, "derivative: error, initial: bumpless}").tasks[0].pid.initial,
            PidInitial::bumpless);
  EXPECT_EQ(variant(kPid, "derivative: error, h: measured}").tasks[1].pid.h, PidPeriod::measured);
  EXPECT_EQ(variant(kFs, "  priority: 0\n  first_ec: error\n").scheduler.policy.first_ec,
            FirstEc::error);
  const Scenario rt = variant(kSched, "scheduling: {policy: edf, set_period: retime}");
  EXPECT_EQ(rt.set_period, SetPeriod::retime);
  EXPECT_EQ(rt.scheduling, fbsched::kernel::Scheduling::edf);
  // Per task, overriding the top-level pid.
  const Scenario per_task =
      variant("    priority: 3\n", "    priority: 3\n    pid: {h: measured, initial: bumpless}\n");
  EXPECT_EQ(per_task.tasks[0].pid.h, PidPeriod::assigned);
  EXPECT_EQ(per_task.tasks[1].pid.h, PidPeriod::measured);
  EXPECT_EQ(per_task.tasks[1].pid.initial, PidInitial::bumpless);
  EXPECT_DOUBLE_EQ(per_task.tasks[1].pid.Ti, 0.7);
  EXPECT_THROW(variant(kPid, "derivative: error, initial: warm}"), fbsched::config::ConfigError);
  EXPECT_THROW(variant(kPid, "derivative: error, h: actual}"), fbsched::config::ConfigError);
  EXPECT_THROW(variant(kFs, "  priority: 0\n  first_ec: one\n"), fbsched::config::ConfigError);
  EXPECT_THROW(variant(kSched, "scheduling: {set_period: later}"), fbsched::config::ConfigError);
  EXPECT_THROW(variant(kSched, "scheduling: {policy: edf, period: 1}"),
               fbsched::config::ConfigError);
}

// --- Defaults: today's outputs, byte for byte ------------------------------

TEST(ScenarioChoices, ExplicitDefaultsReproduceTodaysOutputsByteForByte) {
  Scenario expl;
  {
    std::string text = read_text(paper_path());
    for (const auto& [from, to] :
         {std::pair<std::string, std::string>{kPid,
                                              "derivative: error, initial: zero, h: assigned}"},
          {kSched, "scheduling: {policy: fixed-priority, set_period: keep-release}"},
          {kFs, "  priority: 0\n  first_ec: zero\n"}}) {
      const auto at = text.find(from);
      ASSERT_NE(at, std::string::npos);
      text.replace(at, from.size(), to);
    }
    expl = fbsched::config::parse_scenario(text, "paper.yaml", paper_path().parent_path());
  }
  expl.source = paper_path();
  const auto dir =
      std::filesystem::temp_directory_path() / ("fbsched-choices-" + std::to_string(::getpid()));
  for (const auto& [policy, r] :
       {std::pair<const char*, double>{"ffs", 0.1}, {"ideal", 0.0}, {"open", 0.0}}) {
    fbsched::report::write_outputs(run(paper(), policy, r, 1, true), dir / "a");
    fbsched::report::write_outputs(run(expl, policy, r, 1, true), dir / "b");
    std::size_t files = 0;
    for (const auto& f : std::filesystem::directory_iterator(dir / "a")) {
      // summary.json: all but its provenance (when and where), docs/outputs.md.
      const std::string a(fbsched::report::comparable_summary(read_text(f.path())));
      EXPECT_FALSE(a.empty());
      EXPECT_EQ(a, fbsched::report::comparable_summary(read_text(dir / "b" / f.path().filename())))
          << policy << " " << f.path();
      ++files;
    }
    EXPECT_EQ(files, 6u);
  }
  std::filesystem::remove_all(dir);
  // Today's seed-1 figures (docs/results.md), unchanged.
  const Seed1 s = seed1(paper());
  EXPECT_EQ(s.ideal, "0.0005077272278");
  EXPECT_EQ(s.ffs, "0.0005079885445");
}

// --- Each option's effect on seed 1 (exact) --------------------------------

TEST(ScenarioChoices, BumplessEffectOnSeed1) {
  const Seed1 s = seed1(variant(kPid, "derivative: error, initial: bumpless}"));
  EXPECT_EQ(s.ideal, "0.0005360483314");
  EXPECT_EQ(s.ffs, "0.0005335116681");
}

TEST(ScenarioChoices, FirstEcErrorEffectOnSeed1) {
  const Scenario sc = variant(kFs, "  priority: 0\n  first_ec: error\n");
  // ideal does not use ec: unchanged.
  const Seed1 s = seed1(sc);
  EXPECT_EQ(s.ideal, "0.0005077272278");
  EXPECT_EQ(s.ffs, "0.0005045300603");
}

TEST(ScenarioChoices, MeasuredHEffectOnSeed1) {
  const Seed1 s = seed1(variant(kPid, "derivative: error, h: measured}"));
  EXPECT_EQ(s.ideal, "0.0005143318787");
  EXPECT_EQ(s.ffs, "0.0005061490266");
}

TEST(ScenarioChoices, RetimeEffectOnSeed1) {
  const Seed1 s =
      seed1(variant(kSched, "scheduling: {policy: fixed-priority, set_period: retime}"));
  EXPECT_EQ(s.ideal, "0.0005191025936");
  EXPECT_EQ(s.ffs, "0.0005183105383");
}

// --- Issue 15 acceptance: measured h removes the r = 0.2 outliers -----------

TEST(ScenarioChoices, MeasuredHFfsAtR02HasNoRunAbove0_6mmOverSeeds1To100) {
  const Scenario measured = variant(kPid, "derivative: error, h: measured}");
  double worst = 0.0;
  std::uint64_t worst_seed = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const double e = run(measured, "ffs", 0.2, seed).summary.mean_error;
    EXPECT_LE(e, 0.6e-3) << "seed " << seed;
    if (e > worst) {
      worst = e;
      worst_seed = seed;
    }
  }
  // The figure recorded in docs/results.md.
  EXPECT_EQ(g10(worst), "0.0005630123693") << "seed " << worst_seed;
}

// --- r = 0.2 on the shipped scenario, with the default h_min ----------------
//
// The figures docs/results.md publishes at r = 0.2 (issue 15). h_min (issue 10)
// defaults to a control task's smallest mean execution time (tau1 0.6 ms, tau2
// 0.4 ms); a command with a shorter period is rejected whole, counted, and the
// executor falls back (holds the periods in force, or stretches them to h_max
// when the reading is above U_R). At r = 0.2 that is what happens to the seeds
// that once left the bulk: any change of these outputs must change the docs.

namespace {

struct Pinned {
  std::string mean_error;
  std::uint64_t rejected, fallbacks;
  double fallback_first;
  fbsched::sim::Verdict::Kind verdict;
};

Pinned pinned(const Scenario& sc, const std::string& policy, std::uint64_t seed) {
  const auto s = run(sc, policy, 0.2, seed).summary;
  return {g10(s.mean_error), s.rejected_commands, s.fallback_invocations, s.fallback_first,
          s.verdict.kind};
}

// paper.yaml with h_min out of the way (1 ns, the kernel's resolution): the
// behaviour before issue 10, which docs/results.md's earlier figures show.
Scenario without_h_min() {
  Scenario sc = paper();
  for (auto& t : sc.tasks)
    if (t.kind == fbsched::config::TaskKind::control) t.h_min = 1e-9;
  return sc;
}

}  // namespace

TEST(HMinAtR02, DefaultIsTheSmallestMeanExecutionTime) {
  const Scenario sc = paper();
  ASSERT_EQ(sc.tasks.size(), 3U);
  EXPECT_EQ(sc.tasks[0].h_min, 0.0006);
  EXPECT_EQ(sc.tasks[1].h_min, 0.0004);
}

// One seed whose first bad command h_min rejects: with h_min (the default) and without it.
struct HMinCase {
  const char* policy;
  std::uint64_t seed;
  const char* mean_error;  // with h_min [m], %.10g
  double fallback_first;   // the rejected command's invocation time [s]
  const char* before;      // without h_min [m]
  fbsched::sim::Verdict::Kind before_verdict;
};

void expect_h_min_effect(const HMinCase& c) {
  SCOPED_TRACE(std::string(c.policy) + " seed " + std::to_string(c.seed));
  const Pinned p = pinned(paper(), c.policy, c.seed);
  EXPECT_EQ(p.mean_error, c.mean_error);
  EXPECT_EQ(p.rejected, 1U);
  EXPECT_EQ(p.fallbacks, 1U);
  EXPECT_EQ(p.fallback_first, c.fallback_first);
  EXPECT_EQ(p.verdict, fbsched::sim::Verdict::Kind::degraded);
  const Pinned before = pinned(without_h_min(), c.policy, c.seed);
  EXPECT_EQ(before.mean_error, c.before);
  EXPECT_EQ(before.rejected, 0U);
  EXPECT_EQ(before.verdict, c.before_verdict);
}

TEST(HMinAtR02, FfsSeed7IsRejectedOnceAndStaysInTheBulk) {
  // Invocation 14 (t = 0.28 s) asks for h1 below 0.6 ms: rejected, Û below
  // U_R, so the periods in force are held; 0.4955 mm instead of 1.40 mm.
  // Without h_min the same command is applied and the seed leaves the bulk.
  expect_h_min_effect(
      {"ffs", 7, "0.000495515723", 0.28, "0.001400968178", fbsched::sim::Verdict::Kind::valid});
}

TEST(HMinAtR02, FcuSeed227RejectsItsFirstDecision) {
  // fcu's first decision on Û(0) = 0.004 shortens h1 to 0.018 ms: rejected at
  // invocation 0, nominal periods held, and the run tracks (0.497 mm).
  // Without h_min it is applied, tau2 starves and the y loop diverges (its mean
  // covers the time the run reached) [m].
  expect_h_min_effect(
      {"fcu", 227, "0.0004965830116", 0.0, "34711.08948", fbsched::sim::Verdict::Kind::diverged});
}

TEST(HMinAtR02, FfsSeeds1To10) {
  // The reproduction table's ffs r = 0.2 row (mean over seeds 1-10) and its
  // runs with a rejected command.
  double sum = 0.0;
  std::vector<std::uint64_t> rejected_seeds;
  const Scenario sc = paper();
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto s = run(sc, "ffs", 0.2, seed).summary;
    sum += s.mean_error;
    if (s.rejected_commands > 0) rejected_seeds.push_back(seed);
  }
  EXPECT_EQ(g10(sum / 10.0), "0.0004987483129");
  EXPECT_EQ(rejected_seeds, (std::vector<std::uint64_t>{7}));
}
