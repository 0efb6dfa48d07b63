// SPDX-License-Identifier: Apache-2.0
// Scheduler loss: the executor falls back, holds, and resumes when the
// scheduler returns, in lockstep (the real nodes with a scripted scheduler)
// and in real time (the node on a fake clock, and the executor directly).
#include <gtest/gtest.h>

#include "fbsched/sim/executor.hpp"
#include "fbsched/sim/plant_sim.hpp"
#include "lockstep.hpp"

namespace {

using namespace fbsched;
using Outcome = sim::Invocation::Outcome;
using test::kAnswer;
using test::kHMax;

test::ScriptedScheduler fixed_answer() {
  return test::ScriptedScheduler(
      [](const msg::UtilisationReport& r) { return std::vector{test::answer(r, kAnswer)}; });
}

// The fallback rule (docs/deploy.md): overloaded, every control period goes
// to h_max; otherwise the periods in force are held.
std::vector<double> fallback(const sim::Invocation& inv, const std::vector<double>& before,
                             double u_ref) {
  return inv.measured_utilisation > u_ref ? kHMax : before;
}

TEST(SchedulerLoss, ExecutorFallsBackWhenTheSchedulerIsLostAndResumesWhenItReturns) {
  test::Lockstep run(170, test::ffs_paper());
  auto scheduler = fixed_answer();
  // The scheduler's command writer is gone for reports 105..129 (t = 2.1 .. 2.58 s).
  scheduler.present = [](std::uint64_t j) { return j < 105 || j >= 130; };

  const auto report = run.run(&scheduler);

  // The fallback ran: the executor and the logger say the result is degraded, and why.
  for (const auto& n : report.nodes) {
    const bool judged = n.id == "executor" || n.id == "logger";
    EXPECT_EQ(n.outcome, judged ? node::NodeOutcome::degraded : node::NodeOutcome::completed)
        << n.id << ": " << n.message;
    if (judged) {
      EXPECT_NE(n.message.find("fallback"), std::string::npos) << n.message;
    }
  }
  const auto& rec = run.executor.record();
  ASSERT_EQ(rec.invocations.size(), 200u);
  std::vector<double> before = test::kInitial;
  for (std::size_t j = 0; j < 200; ++j) {
    const auto& inv = rec.invocations[j];
    if (j >= 105 && j < 130) {
      EXPECT_EQ(inv.outcome, Outcome::no_answer) << j;
      EXPECT_EQ(inv.periods, fallback(inv, before, run.sc.scheduler.policy.u_ref)) << j;
    } else {
      EXPECT_EQ(inv.outcome, Outcome::applied) << j;
      EXPECT_EQ(inv.periods, kAnswer) << j;
    }
    before = inv.periods;
  }
  // At 2.1 s the load is 110 %: the first lost invocation is overloaded and
  // stretches to h_max; at h_max it is not, so the periods are then held.
  EXPECT_GT(rec.invocations[105].measured_utilisation, 0.85);
  EXPECT_EQ(rec.invocations[105].periods, kHMax);
  EXPECT_LT(rec.invocations[129].measured_utilisation, 0.85);
  EXPECT_EQ(rec.invocations[129].periods, kHMax);
  EXPECT_EQ(rec.rejected, 0u);
  EXPECT_EQ(rec.foreign, 0u);
  // Lost, the executor does not wait: the whole run costs little fake time.
  EXPECT_LT(run.clock.now() - 1'000'000'000, std::int64_t{2'000'000'000});

  const long degraded = run.status.find("executor", msg::ComponentState::degraded,
                                        "scheduler: no valid command, fallback");
  const long back = run.status.find("executor", msg::ComponentState::running, "scheduler is back");
  ASSERT_GE(degraded, 0);
  ASSERT_GE(back, 0);
  EXPECT_LT(degraded, back);
  EXPECT_DOUBLE_EQ(run.status.all()[static_cast<std::size_t>(degraded)].virtual_time, 2.1);
  EXPECT_GE(run.status.all()[static_cast<std::size_t>(back)].virtual_time, 2.6);
  EXPECT_EQ(run.status.count("executor", msg::ComponentState::degraded), 25u);

  ASSERT_TRUE(run.logger.result());
  const auto& s = run.logger.result()->summary;
  EXPECT_EQ(s.invocations, 200u);
  EXPECT_EQ(s.unanswered_reports, 25u);
  EXPECT_EQ(s.rejected_commands, 0u);
  // summary.json counts the fallback invocations and says when they were.
  EXPECT_EQ(s.fallback_invocations, 25u);
  EXPECT_DOUBLE_EQ(s.fallback_first, 2.1);
  EXPECT_DOUBLE_EQ(s.fallback_last, 2.58);
}

TEST(SchedulerLoss, ExecutorHoldsItsPeriodsWhenASilentSchedulerTimesOutAtLowLoad) {
  nodes::ExecutorOptions eo;
  eo.scheduler_timeout = 1.0;
  test::Lockstep run(171, test::ffs_paper(1.0), eo);
  auto scheduler = fixed_answer();
  scheduler.silent = [](std::uint64_t j) { return j >= 10 && j < 20; };

  double ms = 0;
  node::RunReport report;
  ms = test::wall_ms([&] { report = run.run(&scheduler); });

  // The fallback ran: the executor and the logger say the result is degraded, and why.
  for (const auto& n : report.nodes) {
    const bool judged = n.id == "executor" || n.id == "logger";
    EXPECT_EQ(n.outcome, judged ? node::NodeOutcome::degraded : node::NodeOutcome::completed)
        << n.id << ": " << n.message;
    if (judged) {
      EXPECT_NE(n.message.find("fallback"), std::string::npos) << n.message;
    }
  }
  const auto& rec = run.executor.record();
  ASSERT_EQ(rec.invocations.size(), 50u);
  for (std::size_t j = 0; j < 50; ++j) {
    const auto& inv = rec.invocations[j];
    const bool silent = j >= 10 && j < 20;
    EXPECT_EQ(inv.outcome, silent ? Outcome::no_answer : Outcome::applied) << j;
    if (silent) {
      EXPECT_LT(inv.measured_utilisation, 0.85) << j;
    }
    EXPECT_EQ(inv.periods, kAnswer) << j << ": held, never stretched";
  }
  // Each silent report waited its full fake second; the run took no wall seconds.
  EXPECT_GE(run.clock.now() - 1'000'000'000, std::int64_t{10'000'000'000});
  EXPECT_LT(ms, 2000.0);
  EXPECT_EQ(run.status.count("executor", msg::ComponentState::degraded), 10u);
  ASSERT_TRUE(run.logger.result());
  EXPECT_EQ(run.logger.result()->summary.unanswered_reports, 10u);
}

// ---- real time ----

TEST(SchedulerLossRealtime, ExecutorNodeHoldsThenFallsBackWithNoSchedulerOnAFakeClock) {
  auto sc = test::ffs_paper(0.3);
  sc.scheduler.policy.u_ref = 0.2;  // so that the fallback stretches to h_max
  auto participant = test::inproc(172);
  node::FakeClock clock;
  const auto registry = nodes::policy_registry();
  nodes::ExecutorOptions eo;
  eo.time = nodes::TimeModel::realtime;
  eo.plant = "local";
  eo.speed = 1.0;
  eo.peer_timeout = 0;  // start without a scheduler
  eo.collision_window = 0;
  eo.fallback_after = 5;
  nodes::ExecutorNode executor({sc}, registry, eo);
  node::RuntimeOptions ro;
  ro.clock = &clock;
  ro.print_status = false;
  node::NodeRuntime rt(participant, ro);
  rt.add(executor);

  node::RunReport report;
  const double ms = test::wall_ms([&] { report = rt.run(); });

  ASSERT_EQ(report.nodes.size(), 1u);
  // The fallback ran at the fifth silent invocation: degraded.
  EXPECT_EQ(report.nodes[0].outcome, node::NodeOutcome::degraded) << report.nodes[0].message;
  const auto& rec = executor.record();
  ASSERT_EQ(rec.invocations.size(), 15u);
  for (std::size_t j = 0; j < 15; ++j) {
    // fallback_after = 5: the first four silent invocations hold, the fifth falls back.
    EXPECT_EQ(rec.invocations[j].outcome, j < 4 ? Outcome::held : Outcome::no_answer) << j;
    EXPECT_EQ(rec.invocations[j].periods, j < 4 ? test::kInitial : kHMax) << j;
  }
  EXPECT_GE(clock.now() - 1'000'000'000, std::int64_t{300'000'000}) << "paced on the fake clock";
  EXPECT_LT(ms, 1000.0);
}

/// A real-time scheduler port whose answers are scripted per report j: the
/// command it has by then (for an earlier report), or none.
class ScriptedRealtimePort final : public sim::SchedulerPort {
 public:
  std::function<std::optional<sim::Command>(std::uint64_t j)> newest;
  sim::Answer decide(const sim::Report& r, sim::CommandAcceptance& accept) override {
    sim::Answer a;
    auto c = newest(r.seq);
    if (!c) return a;
    if (accept.offer(*c, r.seq))
      a.rejected = true;
    else
      a.command = std::move(*c);
    return a;
  }
};

TEST(SchedulerLossRealtime, ExecutorHoldsFallsBackAfterFallbackAfterAndResumesOnTheNextCommand) {
  auto sc = test::ffs_paper(0.4);
  sc.scheduler.policy.u_ref = 0.2;
  sim::PlantSim plant(sc);
  ScriptedRealtimePort port;
  // j = 1..4 get the answer to j - 1; j = 5..11 nothing (lost); j = 12 the
  // answer to 11; j = 13 the same command again (stale); then answers again.
  port.newest = [](std::uint64_t j) -> std::optional<sim::Command> {
    if (j == 0 || (j >= 5 && j < 12)) return std::nullopt;
    if (j == 13) return sim::Command{11, kAnswer};
    return sim::Command{j - 1, kAnswer};
  };
  sim::ExecutorSettings settings;
  settings.realtime = true;
  settings.fallback_after = 3;
  sim::Executor ex(sc, plant, &port, settings);

  ex.run();

  const auto& inv = ex.record().invocations;
  ASSERT_EQ(inv.size(), 20u);
  const std::vector<Outcome> want{
      Outcome::held,      Outcome::applied,   Outcome::applied,   Outcome::applied,
      Outcome::applied,   Outcome::held,      Outcome::held,      Outcome::no_answer,
      Outcome::no_answer, Outcome::no_answer, Outcome::no_answer, Outcome::no_answer,
      Outcome::applied,   Outcome::held,      Outcome::applied,   Outcome::applied,
      Outcome::applied,   Outcome::applied,   Outcome::applied,   Outcome::applied};
  std::vector<Outcome> got;
  for (const auto& i : inv) got.push_back(i.outcome);
  EXPECT_EQ(got, want);
  EXPECT_EQ(inv[0].periods, test::kInitial);
  for (std::size_t j : {1u, 2u, 3u, 4u, 5u, 6u}) EXPECT_EQ(inv[j].periods, kAnswer) << j;
  for (std::size_t j = 7; j < 12; ++j) EXPECT_EQ(inv[j].periods, kHMax) << j;
  for (std::size_t j = 12; j < 20; ++j) EXPECT_EQ(inv[j].periods, kAnswer) << j;
  EXPECT_EQ(ex.record().rejected, 1u) << "the stale repeat";
}

}  // namespace
