// SPDX-License-Identifier: Apache-2.0
// The scheduler host: one policy per executor, restarts, replays and truth pairing.
#include "fbsched/sched/host.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace fbsched::sched;

namespace {

// Periods and h_max are powers of two, so every expected period below is exact.
PolicySpec spec(const std::string& name) {
  PolicySpec s;
  s.name = name;
  s.u_ref = 0.85;
  s.h_max = {1.0, 1.0};
  return s;
}

HostReport report(std::uint32_t executor, std::uint64_t seq, double u, std::int64_t sent) {
  return {executor, seq, 0.02 * static_cast<double>(seq), u, {0.5, 0.25}, sent, {}, 0.0};
}

// Table 2 at e = 0 and ec <= -0.3 (saturated to -6): q = 5.
constexpr double kEtaAfterDrop = 1.0 + 5.0 / 14.0;

}  // namespace

TEST(SchedulerHost, AnswersEachReportAtOnceWithThePolicysPeriodsAndEta) {
  const auto reg = PolicyRegistry::builtin();
  SchedulerHost host(reg, spec("ffs"));
  std::vector<Decision> out;

  host.on_report(report(7, 0, 0.85, 100), out);

  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].executor_id, 7u);
  EXPECT_EQ(out[0].seq, 0u);
  EXPECT_EQ(out[0].periods, (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(out[0].eta, 1.0);
  EXPECT_EQ(out[0].report_sent_ns, 100);
  EXPECT_EQ(host.decisions(), 1u);
  EXPECT_FALSE(host.needs_truth());
  EXPECT_TRUE(host.invoked());
}

TEST(SchedulerHost, ALowerSeqSentLaterIsARestartAndGetsAFreshPolicy) {
  const auto reg = PolicyRegistry::builtin();
  SchedulerHost host(reg, spec("ffs"));
  std::vector<Decision> out;
  host.on_report(report(1, 0, 0.5, 100), out);
  host.on_report(report(1, 1, 0.5, 200), out);
  out.clear();

  host.on_report(report(1, 0, 0.85, 300), out);

  // A fresh policy has no e(j-1): ec = 0 and eta = 1. The old one would have
  // seen ec = -0.35 and stretched the periods by kEtaAfterDrop.
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].seq, 0u);
  EXPECT_EQ(out[0].eta, 1.0);
  EXPECT_EQ(out[0].periods, (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(host.restarts(), 1u);
  EXPECT_EQ(host.ignored(), 0u);
}

TEST(SchedulerHost, ARestartedExecutorsNextReportsContinueItsNewRun) {
  const auto reg = PolicyRegistry::builtin();
  SchedulerHost host(reg, spec("ffs"));
  std::vector<Decision> out;
  for (std::uint64_t j = 0; j < 3; ++j) host.on_report(report(1, j, 0.5, 100 + 10 * j), out);
  host.on_report(report(1, 0, 0.5, 500), out);
  out.clear();

  host.on_report(report(1, 1, 0.85, 600), out);

  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].seq, 1u);
  EXPECT_EQ(out[0].eta, kEtaAfterDrop);
  EXPECT_EQ(host.restarts(), 1u);
}

TEST(SchedulerHost, AReplayOrDuplicateSentEarlierIsIgnored) {
  const auto reg = PolicyRegistry::builtin();
  SchedulerHost host(reg, spec("ffs"));
  std::vector<Decision> out;
  for (std::uint64_t j = 0; j < 3; ++j) host.on_report(report(1, j, 0.85, 100 * (j + 1)), out);
  out.clear();

  host.on_report(report(1, 1, 0.85, 200), out);  // transient-local replay
  host.on_report(report(1, 0, 0.85, 100), out);  // a duplicate of an older one

  EXPECT_TRUE(out.empty());
  EXPECT_EQ(host.ignored(), 2u);
  EXPECT_EQ(host.restarts(), 0u);
  EXPECT_EQ(host.decisions(), 3u);
}

// Issue 10: the executor sends its newest report again when the owner of its
// commands changed (a hot standby took over); the answer is asked for again,
// and repeated, not decided a second time.
TEST(SchedulerHost, TheNewestReportSentAgainIsAnsweredWithARepeat) {
  const auto reg = PolicyRegistry::builtin();
  SchedulerHost host(reg, spec("ffs"));
  std::vector<Decision> out;
  for (std::uint64_t j = 0; j < 3; ++j) host.on_report(report(1, j, 0.85, 100 * (j + 1)), out);
  out.clear();

  host.on_report(report(1, 2, 0.85, 300), out);  // report 2 again, same send time

  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].repeat);
  EXPECT_EQ(out[0].seq, 2u);
  EXPECT_EQ(out[0].executor_id, 1u);
  EXPECT_EQ(host.repeats(), 1u);
  EXPECT_EQ(host.ignored(), 0u);
  EXPECT_EQ(host.decisions(), 3u);  // nothing decided twice: the policy state is unchanged
}

TEST(SchedulerHost, IdealAnswersWhenTruthArrivesAfterTheReport) {
  const auto reg = PolicyRegistry::builtin();
  auto s = spec("ideal");
  s.u_ref = 0.75;
  SchedulerHost host(reg, s);
  std::vector<Decision> out;

  host.on_report(report(3, 0, 0.9, 100), out);
  const bool waited = out.empty();
  host.on_truth({3, 0, {0.0625, 0.03125}, 0.25}, out);

  // eta = (0.0625/0.5 + 0.03125/0.25) / (0.75 - 0.25) = 0.5.
  EXPECT_TRUE(host.needs_truth());
  EXPECT_TRUE(waited);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].executor_id, 3u);
  EXPECT_EQ(out[0].periods, (std::vector<double>{0.25, 0.125}));
  EXPECT_EQ(out[0].eta, 0.5);
}

TEST(SchedulerHost, IdealAnswersWhenTruthArrivesBeforeTheReport) {
  const auto reg = PolicyRegistry::builtin();
  auto s = spec("ideal");
  s.u_ref = 0.75;
  SchedulerHost host(reg, s);
  std::vector<Decision> out;

  host.on_truth({3, 0, {0.0625, 0.03125}, 0.25}, out);
  const bool waited = out.empty();
  host.on_report(report(3, 0, 0.9, 100), out);

  EXPECT_TRUE(waited);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].periods, (std::vector<double>{0.25, 0.125}));
  EXPECT_EQ(out[0].eta, 0.5);
}

TEST(SchedulerHost, IdealPairsEachReportWithTheTruthOfItsOwnSeq) {
  const auto reg = PolicyRegistry::builtin();
  auto s = spec("ideal");
  s.u_ref = 0.75;
  SchedulerHost host(reg, s);
  std::vector<Decision> out;

  host.on_report(report(3, 0, 0.9, 100), out);
  host.on_report(report(3, 1, 0.9, 200), out);
  host.on_truth({3, 1, {0.125, 0.0625}, 0.25}, out);  // eta 1
  host.on_truth({3, 0, {0.0625, 0.03125}, 0.25}, out);

  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].seq, 1u);
  EXPECT_EQ(out[0].eta, 1.0);
  EXPECT_EQ(out[1].seq, 0u);
  EXPECT_EQ(out[1].eta, 0.5);
}

TEST(SchedulerHost, EachExecutorIdHasItsOwnPolicyHistory) {
  const auto reg = PolicyRegistry::builtin();
  SchedulerHost host(reg, spec("ffs"));
  std::vector<Decision> out;
  host.on_report(report(1, 0, 0.5, 100), out);
  host.on_report(report(1, 1, 0.5, 200), out);
  out.clear();

  host.on_report(report(2, 0, 0.85, 300), out);
  host.on_report(report(1, 2, 0.85, 400), out);

  // Executor 2 starts with ec = 0; executor 1 still remembers e = 0.35.
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].executor_id, 2u);
  EXPECT_EQ(out[0].eta, 1.0);
  EXPECT_EQ(out[1].executor_id, 1u);
  EXPECT_EQ(out[1].eta, kEtaAfterDrop);
  EXPECT_EQ(host.executors(), 2u);
  EXPECT_EQ(host.restarts(), 0u);
}

TEST(SchedulerHost, ExecutorsAliveCountsThoseThatReportedWithinTheWindow) {
  const auto reg = PolicyRegistry::builtin();
  SchedulerHost host(reg, spec("ffs"));
  std::vector<Decision> out;
  host.on_report(report(1, 0, 0.85, 100), out);
  host.on_report(report(2, 0, 0.85, 900), out);
  host.on_report(report(3, 0, 0.85, 950), out);

  EXPECT_EQ(host.executors_alive(1000, 500), 2u);
  EXPECT_EQ(host.executors_alive(1000, 901), 3u);
  EXPECT_EQ(host.executors_alive(1000, 50), 0u);
  EXPECT_EQ(host.executors(), 3u);
}

TEST(SchedulerHost, AnUnknownPolicyIsRefusedAtConstruction) {
  const auto reg = PolicyRegistry::builtin();

  EXPECT_THROW(SchedulerHost(reg, spec("no-such-policy")), PolicyError);
}

TEST(SchedulerHost, OpenLoopIsNotInvoked) {
  const auto reg = PolicyRegistry::builtin();

  const SchedulerHost host(reg, spec("open"));

  EXPECT_FALSE(host.invoked());
  EXPECT_FALSE(host.needs_truth());
}
