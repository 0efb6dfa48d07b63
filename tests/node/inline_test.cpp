// SPDX-License-Identifier: Apache-2.0
// Answering inside the listener: a node whose step never waits
// (steps_inline()) is stepped on the thread that delivered its data while the
// runtime's own thread sleeps, and its lifecycle stays on the runtime's
// thread. The in-process transport calls data callbacks on the writer's
// thread, which stands in for the vendor's receive thread here.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "fbsched/node/runtime.hpp"
#include "support.hpp"

namespace {

using namespace fbsched;
using namespace std::chrono_literals;

constexpr const char* kRequests = "fbsched/test/inline_request";
constexpr const char* kAnswers = "fbsched/test/inline_answer";

transport::QosProfile reliable() {
  transport::QosProfile q;
  q.name = "test";
  q.history = transport::History::keep_all;
  return q;
}

/// Answers each report with the command of the same seq; done after `last`.
class Echo final : public node::Node {
 public:
  Echo(bool inline_steps, std::uint64_t last) : inline_(inline_steps), last_(last) {}
  [[nodiscard]] std::string_view id() const noexcept override { return "echo"; }
  [[nodiscard]] msg::ComponentKind kind() const noexcept override {
    return msg::ComponentKind::other;
  }
  [[nodiscard]] bool steps_inline() const noexcept override { return inline_; }
  void configure(node::NodeContext& ctx) override {
    in_.emplace(ctx.reader<msg::UtilisationReport>(kRequests, reliable()));
    out_.emplace(ctx.writer<msg::PeriodCommand>(kAnswers, reliable()));
  }
  void activate(node::NodeContext&) override { runtime_thread = std::this_thread::get_id(); }
  node::StepResult step(node::NodeContext&) override {
    buf_.clear();
    in_->take(buf_);
    bool done = false;
    for (const auto& s : buf_) {
      {
        const std::lock_guard lock(mutex);
        answered_on.emplace_back(s.data.seq, std::this_thread::get_id());
      }
      msg::PeriodCommand c;
      c.executor_id = s.data.executor_id;
      c.seq = s.data.seq;
      (void)out_->write(c);
      done = done || s.data.seq == last_;
    }
    // A long idle: the runtime's thread sleeps until data wakes it.
    return done ? node::StepResult::done() : node::StepResult::idle();
  }
  void deactivate(node::NodeContext&, bool) override {
    deactivated_on = std::this_thread::get_id();
  }

  std::mutex mutex;
  std::vector<std::pair<std::uint64_t, std::thread::id>> answered_on;
  std::thread::id runtime_thread, deactivated_on;

 private:
  bool inline_;
  std::uint64_t last_;
  std::optional<transport::Reader<msg::UtilisationReport>> in_;
  std::optional<transport::Writer<msg::PeriodCommand>> out_;
  std::vector<transport::Sample<msg::UtilisationReport>> buf_;
};

struct Exchange {
  explicit Exchange(std::uint32_t domain)
      : p(test::inproc(domain)),
        requests(p.create_writer<msg::UtilisationReport>(kRequests, reliable())),
        answers(p.create_reader<msg::PeriodCommand>(kAnswers, reliable())) {}
  /// Sends report `seq` and waits (bounded) for its answer.
  bool round_trip(std::uint64_t seq) {
    // Volatile: a request written before the node's reader exists is lost.
    if (!requests.wait_for_matched(1, 5s) || !answers.wait_for_matched(1, 5s)) return false;
    msg::UtilisationReport r;
    r.executor_id = 1;
    r.seq = seq;
    if (!requests.write(r)) return false;
    for (int i = 0; i < 2000; ++i) {
      buf.clear();
      answers.take(buf);
      for (const auto& s : buf)
        if (s.data.seq == seq) return true;
      std::this_thread::sleep_for(1ms);
    }
    return false;
  }
  transport::Participant p;
  transport::Writer<msg::UtilisationReport> requests;
  transport::Reader<msg::PeriodCommand> answers;
  std::vector<transport::Sample<msg::PeriodCommand>> buf;
};

/// Runs a runtime on a thread of its own; stops and joins it on the way out.
struct Runner {
  explicit Runner(node::NodeRuntime& rt) : rt_(rt), thread_([this] { report = rt_.run(); }) {}
  ~Runner() {
    if (thread_.joinable()) {
      rt_.stop();
      thread_.join();
    }
  }
  void join() { thread_.join(); }
  std::optional<node::RunReport> report;

 private:
  node::NodeRuntime& rt_;
  std::thread thread_;
};

node::RuntimeOptions sleepy() {
  node::RuntimeOptions o;
  o.print_status = false;
  o.poll_ns = 5'000'000'000;  // nothing but data wakes it within a test
  return o;
}

TEST(InlineSteps, ANodeThatNeverWaitsAnswersOnTheDeliveringThreadAndEndsOnTheRuntimes) {
  Exchange ex(171);
  Echo echo(true, 5);
  auto participant = test::inproc(171);
  node::NodeRuntime rt(participant, sleepy());
  rt.add(echo);
  Runner runner(rt);
  auto& report = runner.report;

  ASSERT_TRUE(ex.round_trip(1));
  for (std::uint64_t seq = 2; seq <= 5; ++seq) {
    std::this_thread::sleep_for(100ms);  // the runtime's thread is asleep by now
    ASSERT_TRUE(ex.round_trip(seq)) << "seq " << seq;
  }
  runner.join();

  ASSERT_TRUE(report.has_value());
  EXPECT_TRUE(report->all_completed());
  const auto here = std::this_thread::get_id();
  for (const auto& [seq, thread] : echo.answered_on)
    if (seq >= 2) {
      EXPECT_EQ(thread, here) << "seq " << seq << " was not answered inline";
    }
  EXPECT_EQ(echo.answered_on.size(), 5u);
  // The step that returned done ran here; its deactivation did not.
  EXPECT_EQ(echo.deactivated_on, echo.runtime_thread);
  EXPECT_NE(echo.runtime_thread, here);
}

TEST(InlineSteps, ANodeThatMayWaitIsSteppedOnlyOnTheRuntimesThread) {
  Exchange ex(172);
  Echo echo(false, 3);
  auto participant = test::inproc(172);
  node::NodeRuntime rt(participant, sleepy());
  rt.add(echo);
  Runner runner(rt);
  auto& report = runner.report;

  for (std::uint64_t seq = 1; seq <= 3; ++seq) {
    std::this_thread::sleep_for(50ms);
    ASSERT_TRUE(ex.round_trip(seq)) << "seq " << seq;
  }
  runner.join();

  ASSERT_TRUE(report.has_value());
  EXPECT_TRUE(report->all_completed());
  ASSERT_EQ(echo.answered_on.size(), 3u);
  for (const auto& [seq, thread] : echo.answered_on)
    EXPECT_EQ(thread, echo.runtime_thread) << "seq " << seq;
}

TEST(InlineSteps, AStopEndsARuntimeWhoseNodeStepsInline) {
  Exchange ex(173);
  Echo echo(true, 1000);
  auto participant = test::inproc(173);
  node::RuntimeOptions o = sleepy();
  o.poll_ns = 20'000'000;
  node::NodeRuntime rt(participant, o);
  rt.add(echo);
  Runner runner(rt);
  auto& report = runner.report;
  ASSERT_TRUE(ex.round_trip(1));
  std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(ex.round_trip(2));

  rt.stop();
  runner.join();

  ASSERT_TRUE(report.has_value());
  ASSERT_EQ(report->nodes.size(), 1u);
  EXPECT_EQ(report->nodes[0].outcome, node::NodeOutcome::stopped);
  EXPECT_EQ(echo.deactivated_on, echo.runtime_thread);
}

/// Watches other components' status and writes its own at every step: what every node does.
class StatusWatcher final : public node::Node {
 public:
  [[nodiscard]] std::string_view id() const noexcept override { return "watcher"; }
  [[nodiscard]] msg::ComponentKind kind() const noexcept override {
    return msg::ComponentKind::other;
  }
  [[nodiscard]] bool steps_inline() const noexcept override { return true; }
  void configure(node::NodeContext& ctx) override {
    in_.emplace(ctx.reader<msg::ComponentStatus>(transport::topics::component_status));
  }
  void activate(node::NodeContext&) override { runtime_thread = std::this_thread::get_id(); }
  node::StepResult step(node::NodeContext& ctx) override {
    buf_.clear();
    in_->take(buf_);
    for (const auto& s : buf_)
      if (s.info.valid_data && s.data.component_id == "other") {
        const std::lock_guard lock(mutex);
        seen_on.push_back(std::this_thread::get_id());
        // On Cyclone DDS this write, inside the status reader's own callback, waited for that
        // callback to return: the node hung (a real-time plant, 3 of 20 runs).
        ctx.status().set(msg::ComponentState::running, static_cast<double>(seen_on.size()));
      }
    const std::lock_guard lock(mutex);
    return seen_on.size() >= 3 ? node::StepResult::done() : node::StepResult::idle();
  }
  void deactivate(node::NodeContext&, bool) override {}
  std::mutex mutex;
  std::vector<std::thread::id> seen_on;
  std::thread::id runtime_thread;

 private:
  std::optional<transport::Reader<msg::ComponentStatus>> in_;
  std::vector<transport::Sample<msg::ComponentStatus>> buf_;
};

// Status (and heartbeat) readers wake the runtime but never step nodes on the delivering
// thread: every node writes those topics itself (node::NodeContext::steps_inline_on).
TEST(InlineSteps, AStatusSampleWakesTheRuntimeButNeverStepsInline) {
  EXPECT_FALSE(node::NodeContext::steps_inline_on(transport::topics::component_status));
  EXPECT_FALSE(node::NodeContext::steps_inline_on(transport::topics::heartbeat));
  EXPECT_TRUE(node::NodeContext::steps_inline_on(transport::topics::actuator_command));
  auto other = test::inproc(174);
  auto w = other.create_writer<msg::ComponentStatus>(transport::topics::component_status);
  StatusWatcher watcher;
  auto participant = test::inproc(174);
  node::NodeRuntime rt(participant, sleepy());
  rt.add(watcher);
  Runner runner(rt);
  ASSERT_TRUE(w.wait_for_matched(1, 5s));
  for (int i = 0; i < 3; ++i) {
    std::this_thread::sleep_for(100ms);  // the runtime's thread is asleep by now
    msg::ComponentStatus st;
    st.component_id = "other";
    st.state = msg::ComponentState::running;
    ASSERT_TRUE(w.write(st));
  }
  runner.join();
  ASSERT_TRUE(runner.report.has_value());
  EXPECT_TRUE(runner.report->all_completed());
  ASSERT_EQ(watcher.seen_on.size(), 3u);
  for (const auto& t : watcher.seen_on) EXPECT_EQ(t, watcher.runtime_thread);
}

TEST(Waker, SpinSeesANotifyFromAnotherThreadAndOtherwiseGivesUpAfterItsTime) {
  node::Waker w;
  const auto seen = w.generation();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(w.spin(seen, 2'000'000));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 2ms);

  std::thread t([&] {
    std::this_thread::sleep_for(5ms);
    w.notify();
  });
  EXPECT_TRUE(w.spin(seen, 5'000'000'000));
  t.join();
}

}  // namespace
