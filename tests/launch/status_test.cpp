// SPDX-License-Identifier: Apache-2.0
// The status protocol, the live display and wait-status wording: pure functions.
#include "fbsched/launch/status.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include "fbsched/launch/supervisor.hpp"

namespace fbsched::launch {
namespace {

TEST(StatusLine, ParsesStateTimeAndMessage) {
  const auto s = parse_status("@status running 1.25 FS invocation 62");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state, State::running);
  EXPECT_DOUBLE_EQ(s->virtual_time, 1.25);
  EXPECT_EQ(s->message, "FS invocation 62");
}

TEST(StatusLine, MessageIsOptionalAndTrimmed) {
  const auto t = parse_status("@status  degraded\t2e-3   ");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->state, State::degraded);
  EXPECT_DOUBLE_EQ(t->virtual_time, 0.002);
  EXPECT_EQ(t->message, "");
}

TEST(StatusLine, EveryStateRoundTrips) {
  for (const State st : {State::starting, State::ready, State::running, State::degraded,
                         State::stopping, State::stopped, State::failed}) {
    const auto s = parse_status("@status " + std::string(to_string(st)) + " 0");
    ASSERT_TRUE(s) << to_string(st);
    EXPECT_EQ(s->state, st);
  }
}

TEST(StatusLine, OrdinaryAndMalformedLinesAreNotStatus) {
  for (const char* l : {"", "hello", "@statusrunning 1", "@status", "@status running",
                        "@status sleeping 1", "@status running one", "@status running nan",
                        "@status running inf", "@status running 1x", "  info: @status running 1"}) {
    EXPECT_FALSE(parse_status(l)) << l;
  }
}

TEST(WaitStatus, DescribesExitAndSignal) {
  EXPECT_EQ(describe_wait_status(3 << 8), "exited with status 3");
  EXPECT_EQ(describe_wait_status(SIGKILL), "was killed by signal 9 (Killed)");
  EXPECT_EQ(describe_wait_status(SIGSEGV | 0x80),
            "was killed by signal 11 (Segmentation fault), core dumped");
}

TEST(LiveDisplay, RowsShowProcessStateAndFitTheWidth) {
  const std::vector<ProcessView> rows{
      {"scheduler", 1234, "cyclonedds", "running", 1.5, true, "policy ffs"},
      {"logger", 0, "fastdds", "pending", 0.0, false, std::string(200, 'x')}};
  const auto lines = render_display("paper-mixed", 2.3, rows, 80);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_NE(lines[0].find("paper-mixed"), std::string::npos);
  EXPECT_NE(lines[0].find("wall 2.3 s"), std::string::npos);
  EXPECT_EQ(lines[2].rfind("scheduler 1234    cyclonedds running", 0), 0u) << lines[2];
  EXPECT_NE(lines[2].find("1.500"), std::string::npos);
  EXPECT_NE(lines[2].find("policy ffs"), std::string::npos);
  EXPECT_NE(lines[3].find(" -       fastdds"), std::string::npos) << lines[3];
  for (const auto& l : lines) EXPECT_LE(l.size(), 80u);
}

TEST(LiveDisplay, ControlCharactersAreReplaced) {
  const auto lines =
      render_display("d", 0.0, {{"a", 1, "fastdds", "running", 0.0, true, "bad\x1b[2Jesc"}}, 200);
  EXPECT_EQ(lines[2].find('\x1b'), std::string::npos);
}

}  // namespace
}  // namespace fbsched::launch
