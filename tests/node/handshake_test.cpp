// SPDX-License-Identifier: Apache-2.0
// The start and end handshakes of a lockstep run, and missing peers.
#include <gtest/gtest.h>

#include "lockstep.hpp"

namespace {

using namespace fbsched;
using State = msg::ComponentState;

class TimeLog {
 public:
  explicit TimeLog(transport::Participant& p)
      : reader_(p.create_reader<msg::TimeControl>(
            transport::topics::time_control,
            test::keep_all(p.qos().for_topic(transport::topics::time_control)))) {}
  std::vector<msg::TimeControl> all() {
    std::vector<transport::Sample<msg::TimeControl>> buf;
    reader_.take(buf);
    for (auto& s : buf)
      if (s.info.valid_data) log_.push_back(std::move(s.data));
    return log_;
  }

 private:
  transport::Reader<msg::TimeControl> reader_;
  std::vector<msg::TimeControl> log_;
};

test::ScriptedScheduler fixed_answer() {
  return test::ScriptedScheduler(
      [](const msg::UtilisationReport& r) { return std::vector{test::answer(r, test::kAnswer)}; });
}

TEST(Handshake, ExecutorStartsTheRunOnlyAfterTheSchedulerAnsweredItsStartUpProbe) {
  test::Lockstep run(190, test::ffs_paper(0.2));
  TimeLog time(run.participant);
  auto scheduler = fixed_answer();

  const auto report = run.run(&scheduler);

  EXPECT_TRUE(report.all_completed());
  ASSERT_GE(scheduler.received.size(), 2u);
  EXPECT_EQ(scheduler.received.front(), wire::kProbeSeq) << "the probe comes first";
  std::vector<std::uint64_t> real(scheduler.received.begin(), scheduler.received.end());
  std::erase(real, wire::kProbeSeq);
  std::vector<std::uint64_t> want;
  for (std::uint64_t j = 0; j < 10; ++j) want.push_back(wire::to_wire_seq(j));
  EXPECT_EQ(real, want) << "reports 1..10 on the wire, each once";
  const auto tc = time.all();
  ASSERT_EQ(tc.size(), 2u);
  EXPECT_EQ(tc[0].kind, msg::TimeControlKind::run_start);
  EXPECT_EQ(tc[0].executor_id, 1u);
  EXPECT_DOUBLE_EQ(tc[0].horizon, 0.2);
}

TEST(Handshake, ASchedulerThatNeverAnswersTheProbeFailsTheExecutorAfterItsTimeout) {
  test::Lockstep run(191, test::ffs_paper(0.2));
  TimeLog time(run.participant);
  auto scheduler = fixed_answer();
  scheduler.answer_probes = false;

  node::RunReport report;
  const double ms = test::wall_ms([&] { report = run.run(&scheduler); });

  const auto& ex = test::Lockstep::of(report, "executor");
  EXPECT_EQ(ex.outcome, node::NodeOutcome::failed);
  EXPECT_EQ(ex.message,
            "no answer from the scheduler to the start-up handshake appeared within 15 s "
            "(domain 191, vendor inproc)");
  EXPECT_EQ(test::Lockstep::of(report, "logger").outcome, node::NodeOutcome::stopped);
  EXPECT_TRUE(time.all().empty()) << "no run started";
  EXPECT_FALSE(run.logger.result());
  EXPECT_GE(run.clock.now() - 1'000'000'000, std::int64_t{15'000'000'000});
  EXPECT_LT(ms, 1000.0);
}

TEST(Handshake, ExecutorAnnouncesTheEndAndStopsOnlyAfterTheLoggerHasEveryTrace) {
  test::Lockstep run(192, test::ffs_paper(0.2));
  TimeLog time(run.participant);
  auto scheduler = fixed_answer();

  const auto report = run.run(&scheduler);

  EXPECT_TRUE(report.all_completed());
  const auto tc = time.all();
  ASSERT_EQ(tc.size(), 2u);
  EXPECT_EQ(tc[1].kind, msg::TimeControlKind::run_end);
  EXPECT_EQ(tc[1].seq, 1u);
  EXPECT_DOUBLE_EQ(tc[1].virtual_time, 0.2);
  const long stopping = run.status.find("executor", State::stopping, "done: 0.200 s virtual");
  const long logger_stopped = run.status.find("logger", State::stopped);
  const long executor_stopped = run.status.find("executor", State::stopped);
  const long plant_stopped = run.status.find("plant", State::stopped);
  ASSERT_GE(stopping, 0);
  ASSERT_GE(logger_stopped, 0);
  EXPECT_LT(stopping, logger_stopped);
  EXPECT_LT(logger_stopped, executor_stopped);
  EXPECT_LT(logger_stopped, plant_stopped);
  EXPECT_EQ(run.status.find("logger", State::failed), -1);
  ASSERT_TRUE(run.logger.result());
  EXPECT_EQ(run.logger.result()->invocations.size(), 10u);
  EXPECT_EQ(run.logger.result()->windows.size(), 10u);
}

TEST(MissingPeer, ExecutorWithoutASchedulerFailsNamingItAfterFifteenFakeSeconds) {
  test::Lockstep run(193, test::ffs_paper(0.2));

  node::RunReport report;
  const double ms = test::wall_ms([&] { report = run.run(nullptr); });

  const auto& ex = test::Lockstep::of(report, "executor");
  EXPECT_EQ(ex.outcome, node::NodeOutcome::failed);
  EXPECT_EQ(ex.message,
            "no scheduler (topics fbsched/utilisation_report, fbsched/period_command) appeared "
            "within 15 s (domain 193, vendor inproc)");
  EXPECT_GE(run.status.find("executor", State::failed, "no scheduler (topics"), 0);
  EXPECT_EQ(test::Lockstep::of(report, "plant").outcome, node::NodeOutcome::completed);
  EXPECT_EQ(test::Lockstep::of(report, "logger").outcome, node::NodeOutcome::stopped);
  EXPECT_GE(run.clock.now() - 1'000'000'000, std::int64_t{15'000'000'000});
  EXPECT_LT(ms, 1000.0);
}

TEST(MissingPeer, ExecutorWithoutALoggerFailsNamingIt) {
  auto sc = test::ffs_paper(0.2);
  test::Lockstep run(194, sc);
  auto scheduler = fixed_answer();
  // Only plant, scheduler and executor: the logger is missing.
  node::RuntimeOptions ro;
  ro.clock = &run.clock;
  ro.print_status = false;
  node::NodeRuntime rt(run.participant, ro);
  rt.add(run.plant);
  rt.add(scheduler);
  rt.add(run.executor);

  const auto report = rt.run();

  const auto& ex = test::Lockstep::of(report, "executor");
  EXPECT_EQ(ex.outcome, node::NodeOutcome::failed);
  EXPECT_EQ(ex.message.rfind("no logger (topics fbsched/invocation_record", 0), 0u) << ex.message;
  EXPECT_NE(ex.message.find("within 15 s (domain 194, vendor inproc)"), std::string::npos);
  // What was there: no trace reader, the plant's time_control reader, no logger status.
  EXPECT_NE(ex.message.find("(domain 194, vendor inproc): readers matched: invocation_record 0, "
                            "job_statistics 0, job_events 0; time_control readers 1; no logger "
                            "status heard"),
            std::string::npos)
      << ex.message;
}

}  // namespace
