// SPDX-License-Identifier: Apache-2.0
// Command rejection: a scheduler that answers with bad commands. Each is
// refused and counted once; none is ever applied.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "lockstep.hpp"

namespace {

using namespace fbsched;
using Outcome = sim::Invocation::Outcome;
using test::kAnswer;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Nine refusals: bad values, a wrong count, a stale and a future seq, and a
// duplicate of the valid answer; plus one command for another executor.
std::vector<msg::PeriodCommand> bad_then_valid(const msg::UtilisationReport& r) {
  using test::answer;
  auto stale = answer(r, kAnswer), future = answer(r, kAnswer), foreign = answer(r, kAnswer);
  stale.seq = r.seq - 1;
  future.seq = r.seq + 1;
  foreign.executor_id = r.executor_id + 1;
  return {answer(r, {kNaN, 0.005}),
          answer(r, {0.004, kInf}),
          answer(r, {0.0, 0.005}),
          answer(r, {-0.004, 0.005}),
          answer(r, {0.004, 0.0071}),
          answer(r, {0.004, 0.005, 0.006}),
          stale,
          future,
          foreign,
          answer(r, kAnswer),
          answer(r, kAnswer) /* duplicate */};
}

bool acceptable(const std::vector<double>& p) {
  if (p.size() != 2) return false;
  for (double h : p)
    if (!std::isfinite(h) || h <= 0 || h > 0.007) return false;
  return true;
}

struct Rejection : ::testing::Test {
  Rejection()
      : run(180, test::ffs_paper(1.0)),
        scheduler([this](const msg::UtilisationReport& r) { return script(r); }) {}
  std::vector<msg::PeriodCommand> script(const msg::UtilisationReport& r) {
    const std::uint64_t j = *wire::from_wire_seq(r.seq);
    if (j == 10 || j == 25 || j == 40) return bad_then_valid(r);
    if (j == 20) {  // only refused answers
      auto stale = test::answer(r, kAnswer);
      stale.seq = r.seq - 1;
      return {test::answer(r, {kNaN, kNaN}), stale};
    }
    if (j == 30) {  // only a command for another executor
      auto foreign = test::answer(r, kAnswer);
      foreign.executor_id = 7;
      return {foreign};
    }
    return {test::answer(r, kAnswer)};
  }
  test::Lockstep run;
  test::ScriptedScheduler scheduler;
};

TEST_F(Rejection, EveryBadCommandIsRefusedAndCountedAndNoneIsEverApplied) {
  const auto report = run.run(&scheduler);

  // Invocations whose only commands were refused fell back: executor and logger say degraded.
  for (const auto& n : report.nodes) {
    const bool judged = n.id == "executor" || n.id == "logger";
    EXPECT_EQ(n.outcome, judged ? node::NodeOutcome::degraded : node::NodeOutcome::completed)
        << n.id << ": " << n.message;
  }
  const auto& rec = run.executor.record();
  EXPECT_EQ(rec.rejected, 3u * 9u + 2u);
  EXPECT_EQ(rec.foreign, 3u + 1u);
  ASSERT_EQ(rec.invocations.size(), 50u);
  for (const auto& inv : rec.invocations) {
    EXPECT_EQ(inv.periods, kAnswer) << inv.seq << ": only the valid answer (or a hold of it)";
    EXPECT_TRUE(acceptable(inv.periods)) << inv.seq;
  }
  ASSERT_TRUE(run.logger.result());
  for (const auto& change : run.logger.result()->periods)
    EXPECT_TRUE(change.periods == test::kInitial || change.periods == kAnswer);
  const auto& s = run.logger.result()->summary;
  EXPECT_EQ(s.rejected_commands, 29u);
  EXPECT_EQ(s.foreign_commands, 4u);
}

TEST_F(Rejection, AReportWithBadCandidatesAmongThemGetsItsValidAnswerApplied) {
  (void)run.run(&scheduler);

  const auto& inv = run.executor.record().invocations;
  ASSERT_EQ(inv.size(), 50u);
  for (std::size_t j : {10u, 25u, 40u}) EXPECT_EQ(inv[j].outcome, Outcome::applied) << j;
}

TEST_F(Rejection, AReportAnsweredOnlyByRefusedCommandsIsRejectedAndHeldAtLowLoad) {
  (void)run.run(&scheduler);

  const auto& inv = run.executor.record().invocations;
  ASSERT_EQ(inv.size(), 50u);
  EXPECT_EQ(inv[20].outcome, Outcome::rejected);
  EXPECT_LT(inv[20].measured_utilisation, 0.85);
  EXPECT_EQ(inv[20].periods, kAnswer);
  std::set<std::size_t> not_applied;
  for (std::size_t j = 0; j < inv.size(); ++j)
    if (inv[j].outcome != Outcome::applied) not_applied.insert(j);
  EXPECT_EQ(not_applied, (std::set<std::size_t>{20, 30}));
}

TEST_F(Rejection, AReportAnsweredOnlyForAnotherExecutorGoesUnanswered) {
  (void)run.run(&scheduler);

  const auto& inv = run.executor.record().invocations;
  ASSERT_EQ(inv.size(), 50u);
  EXPECT_EQ(inv[30].outcome, Outcome::no_answer);
  EXPECT_EQ(inv[30].periods, kAnswer);
  ASSERT_TRUE(run.logger.result());
  EXPECT_EQ(run.logger.result()->summary.unanswered_reports, 1u);
}

}  // namespace
