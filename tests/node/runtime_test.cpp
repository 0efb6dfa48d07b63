// SPDX-License-Identifier: Apache-2.0
// NodeRuntime: the lifecycle, failures, stops, server nodes and the fake
// clock, with small scripted nodes over the in-process transport.
#include "fbsched/node/runtime.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "support.hpp"

namespace {

using namespace fbsched;
using node::NodeOutcome;
using node::StepResult;

/// Records every lifecycle call in a shared log as "<id>:<call>".
class Scripted final : public node::Node {
 public:
  Scripted(std::string id, std::vector<std::string>& log) : id_(std::move(id)), log_(log) {}
  std::function<void(node::NodeContext&)> on_configure, on_activate;
  /// Called with the step number (from 1).
  std::function<StepResult(node::NodeContext&, int)> on_step = [](node::NodeContext&, int) {
    return StepResult::idle();
  };
  bool server = false;
  int steps = 0;
  std::optional<bool> aborted;

  [[nodiscard]] std::string_view id() const noexcept override { return id_; }
  [[nodiscard]] msg::ComponentKind kind() const noexcept override {
    return msg::ComponentKind::other;
  }
  [[nodiscard]] bool stop_is_normal() const noexcept override { return server; }
  void configure(node::NodeContext& ctx) override {
    log_.push_back(id_ + ":configure");
    if (on_configure) on_configure(ctx);
  }
  void activate(node::NodeContext& ctx) override {
    log_.push_back(id_ + ":activate");
    if (on_activate) on_activate(ctx);
  }
  StepResult step(node::NodeContext& ctx) override {
    log_.push_back(id_ + ":step");
    return on_step(ctx, ++steps);
  }
  void deactivate(node::NodeContext&, bool a) override {
    aborted = a;
    log_.push_back(id_ + (a ? ":deactivate(aborted)" : ":deactivate"));
  }
  void shutdown(node::NodeContext&) override { log_.push_back(id_ + ":shutdown"); }

 private:
  std::string id_;
  std::vector<std::string>& log_;
};

StepResult done_after(int n, int step) {
  return step >= n ? StepResult::done() : StepResult::busy();
}

struct Fixture : ::testing::Test {
  explicit Fixture(std::uint32_t domain = 160) : participant(test::inproc(domain)) {}
  node::RuntimeOptions options() {
    node::RuntimeOptions o;
    o.clock = &clock;
    o.print_status = false;
    return o;
  }
  const node::NodeReport& report_of(const node::RunReport& r, const std::string& id) {
    for (const auto& n : r.nodes)
      if (n.id == id) return n;
    throw std::runtime_error("no node " + id);
  }
  node::FakeClock clock;
  transport::Participant participant;
  std::vector<std::string> log;
};

using Runtime = Fixture;

TEST_F(Runtime, RunsEachNodeThroughConfigureActivateStepDeactivateShutdownInOrder) {
  Scripted a("a", log), b("b", log);
  a.on_step = [](node::NodeContext&, int k) { return done_after(3, k); };
  b.on_step = [](node::NodeContext&, int k) { return done_after(1, k); };
  node::NodeRuntime rt(participant, options());
  rt.add(a);
  rt.add(b);

  const auto report = rt.run();

  const std::vector<std::string> want{"a:configure", "b:configure",  "a:activate",   "b:activate",
                                      "a:step",      "b:step",       "b:deactivate", "a:step",
                                      "a:step",      "a:deactivate", "a:shutdown",   "b:shutdown"};
  EXPECT_EQ(log, want);
  EXPECT_TRUE(report.all_completed());
  ASSERT_EQ(report.nodes.size(), 2u);
  EXPECT_EQ(report.nodes[0].id, "a");
  EXPECT_EQ(report.nodes[1].id, "b");
}

TEST_F(Runtime, ANodeThrowingInConfigureFailsWithItsMessageAndTheConfiguredOnesAreAborted) {
  Scripted a("a", log), b("b", log), c("c", log);
  b.on_configure = [](node::NodeContext&) { throw node::NodeError("b: bad setting"); };
  node::NodeRuntime rt(participant, options());
  rt.add(a);
  rt.add(b);
  rt.add(c);

  const auto report = rt.run();

  EXPECT_EQ(report_of(report, "b").outcome, NodeOutcome::failed);
  EXPECT_EQ(report_of(report, "b").message, "b: bad setting");
  EXPECT_EQ(report_of(report, "a").outcome, NodeOutcome::stopped);
  EXPECT_EQ(report_of(report, "c").outcome, NodeOutcome::stopped);
  EXPECT_EQ(a.aborted, std::optional<bool>(true));
  EXPECT_EQ(b.aborted, std::optional<bool>(true));
  const std::vector<std::string> want{
      "a:configure", "b:configure", "a:deactivate(aborted)", "b:deactivate(aborted)", "a:shutdown",
      "b:shutdown",  "c:shutdown"};
  EXPECT_EQ(log, want) << "nothing is activated, c is never configured";
  EXPECT_TRUE(report.any_failed());
}

TEST_F(Runtime, ANodeThrowingInActivateFailsAndTheOthersAreDeactivatedAborted) {
  Scripted a("a", log), b("b", log), c("c", log);
  b.on_activate = [](node::NodeContext&) { throw std::runtime_error("b: no device"); };
  node::NodeRuntime rt(participant, options());
  rt.add(a);
  rt.add(b);
  rt.add(c);

  const auto report = rt.run();

  EXPECT_EQ(report_of(report, "b").outcome, NodeOutcome::failed);
  EXPECT_EQ(report_of(report, "b").message, "b: no device");
  EXPECT_EQ(report_of(report, "a").outcome, NodeOutcome::stopped);
  EXPECT_EQ(report_of(report, "c").outcome, NodeOutcome::stopped);
  EXPECT_EQ(a.aborted, std::optional<bool>(true));
  EXPECT_EQ(b.aborted, std::optional<bool>(true));
  EXPECT_EQ(c.aborted, std::optional<bool>(true));
  EXPECT_EQ(a.steps + b.steps + c.steps, 0);
}

TEST_F(Runtime, ANodeThrowingInStepIsReportedFailedOnTheStatusTopicAndTheOthersAreAborted) {
  test::StatusLog status(participant);
  Scripted a("a", log), b("b", log), server("server", log);
  server.server = true;
  b.on_step = [](node::NodeContext&, int k) -> StepResult {
    if (k == 3) throw node::NodeError("b: lost the plant");
    return StepResult::busy();
  };
  node::NodeRuntime rt(participant, options());
  rt.add(server);
  rt.add(a);
  rt.add(b);

  const auto report = rt.run();

  EXPECT_EQ(report_of(report, "b").outcome, NodeOutcome::failed);
  EXPECT_EQ(report_of(report, "b").message, "b: lost the plant");
  EXPECT_EQ(report_of(report, "a").outcome, NodeOutcome::stopped);
  EXPECT_EQ(report_of(report, "server").outcome, NodeOutcome::completed);
  EXPECT_EQ(a.aborted, std::optional<bool>(true));
  EXPECT_EQ(b.aborted, std::optional<bool>(true));
  EXPECT_EQ(server.aborted, std::optional<bool>(false));
  EXPECT_EQ(b.steps, 3);
  EXPECT_GE(status.find("b", msg::ComponentState::failed, "b: lost the plant"), 0);
}

TEST_F(Runtime, StopEndsEveryNodeWithinOneStepAndTheyReportStoppedExceptServerNodes) {
  Scripted a("a", log), b("b", log), server("server", log);
  server.server = true;
  node::NodeRuntime rt(participant, options());
  int a_steps_at_stop = 0, b_steps_at_stop = 0;
  a.on_step = [&](node::NodeContext&, int k) {
    if (k == 5) {
      rt.stop();  // what a signal handler does
      a_steps_at_stop = a.steps;
      b_steps_at_stop = b.steps;
    }
    return StepResult::busy();
  };
  b.on_step = [](node::NodeContext&, int) { return StepResult::busy(); };
  rt.add(server);
  rt.add(a);
  rt.add(b);

  const auto report = rt.run();

  EXPECT_LE(a.steps - a_steps_at_stop, 1);
  EXPECT_LE(b.steps - b_steps_at_stop, 1);
  EXPECT_EQ(report_of(report, "a").outcome, NodeOutcome::stopped);
  EXPECT_EQ(report_of(report, "b").outcome, NodeOutcome::stopped);
  EXPECT_EQ(report_of(report, "server").outcome, NodeOutcome::completed);
  EXPECT_EQ(a.aborted, std::optional<bool>(true));
  EXPECT_EQ(b.aborted, std::optional<bool>(true));
  EXPECT_EQ(server.aborted, std::optional<bool>(false));
  EXPECT_TRUE(report.any_stopped());
}

TEST_F(Runtime, StopEndsANodeWaitingInAwait) {
  Scripted waiter("waiter", log), stopper("stopper", log);
  node::NodeRuntime rt(participant, options());
  bool await_result = true;
  int stopper_steps_at_stop = 0;
  waiter.on_step = [&](node::NodeContext& ctx, int) {
    await_result = ctx.await([] { return false; }, 1e6);
    return StepResult::idle();
  };
  stopper.on_step = [&](node::NodeContext&, int k) {
    if (k == 3) {
      rt.stop();
      stopper_steps_at_stop = k;
    }
    return StepResult::busy();
  };
  rt.add(waiter);
  rt.add(stopper);

  double ms = 0;
  node::RunReport report;
  ms = test::wall_ms([&] { report = rt.run(); });

  EXPECT_FALSE(await_result);
  EXPECT_EQ(waiter.steps, 1);
  EXPECT_LE(stopper.steps - stopper_steps_at_stop, 1)
      << "the other nodes stepped on inside the waiter's await after the stop";
  EXPECT_EQ(report_of(report, "waiter").outcome, NodeOutcome::stopped);
  EXPECT_EQ(report_of(report, "stopper").outcome, NodeOutcome::stopped);
  EXPECT_LT(clock.now() - 1'000'000'000, std::int64_t{1'000'000'000})
      << "the wait did not run to its timeout";
  EXPECT_LT(ms, 1000.0);
}

TEST_F(Runtime, ServerNodesEndOnceEveryOtherNodeEnded) {
  Scripted s1("s1", log), client("client", log), s2("s2", log);
  s1.server = s2.server = true;
  client.on_step = [](node::NodeContext&, int k) { return done_after(4, k); };
  node::NodeRuntime rt(participant, options());
  rt.add(s1);
  rt.add(client);
  rt.add(s2);

  const auto report = rt.run();

  EXPECT_TRUE(report.all_completed());
  EXPECT_EQ(s1.aborted, std::optional<bool>(false));
  EXPECT_EQ(s2.aborted, std::optional<bool>(false));
  const auto pos = [&](const std::string& e) {
    return std::find(log.begin(), log.end(), e) - log.begin();
  };
  EXPECT_LT(pos("client:deactivate"), pos("s1:deactivate"));
  EXPECT_LT(pos("client:deactivate"), pos("s2:deactivate"));
  EXPECT_EQ(client.steps, 4);
}

TEST_F(Runtime, AMissingPeerFailsTheNodeAfterAFakeFifteenSecondsInNoWallTime) {
  test::StatusLog status(participant);
  Scripted a("a", log), other("other", log);
  a.on_activate = [](node::NodeContext& ctx) {
    (void)ctx.await_peers({{"widget (topic test/widget)", [] { return false; }}}, 15.0);
  };
  node::NodeRuntime rt(participant, options());
  rt.add(other);
  rt.add(a);
  const std::int64_t t0 = clock.now();

  node::RunReport report;
  const double ms = test::wall_ms([&] { report = rt.run(); });

  EXPECT_EQ(report_of(report, "a").outcome, NodeOutcome::failed);
  EXPECT_EQ(report_of(report, "a").message,
            "no widget (topic test/widget) appeared within 15 s (domain 160, vendor inproc)");
  EXPECT_EQ(report_of(report, "other").outcome, NodeOutcome::stopped);
  EXPECT_GE(clock.now() - t0, std::int64_t{15'000'000'000});
  EXPECT_LT(clock.now() - t0, std::int64_t{15'100'000'000});
  EXPECT_LT(ms, 500.0);
  EXPECT_GE(status.find("a", msg::ComponentState::failed, "no widget"), 0);
}

TEST_F(Runtime, AwaitKeepsTheOtherNodesSteppingUntilItsPredicateHolds) {
  Scripted waiter("waiter", log), worker("worker", log);
  bool got = false;
  waiter.on_step = [&](node::NodeContext& ctx, int) {
    got = ctx.await([&] { return worker.steps >= 10; }, 5.0);
    return StepResult::done();
  };
  worker.server = true;
  worker.on_step = [](node::NodeContext&, int) { return StepResult::busy(); };
  node::NodeRuntime rt(participant, options());
  rt.add(waiter);
  rt.add(worker);
  const std::int64_t t0 = clock.now();

  const auto report = rt.run();

  EXPECT_TRUE(got);
  EXPECT_GE(worker.steps, 10);
  EXPECT_LE(worker.steps, 11) << "stepped while the waiter waited, then once more at most";
  EXPECT_EQ(clock.now(), t0) << "busy nodes never let the fake clock move";
  EXPECT_TRUE(report.all_completed());
}

TEST_F(Runtime, RetryUntilResendsEveryPeriodUntilAnswered) {
  Scripted a("a", log);
  int sent = 0;
  bool ok = false;
  std::int64_t took = 0;
  a.on_activate = [&](node::NodeContext& ctx) {
    const std::int64_t t0 = ctx.now();
    ok = ctx.retry_until([&] { ++sent; }, [&] { return sent >= 4; }, 0.05, 15.0);
    took = ctx.now() - t0;
  };
  a.on_step = [](node::NodeContext&, int) { return StepResult::done(); };
  node::NodeRuntime rt(participant, options());
  rt.add(a);

  (void)rt.run();

  EXPECT_TRUE(ok);
  EXPECT_EQ(sent, 4);
  EXPECT_EQ(took, std::int64_t{150'000'000}) << "three fake periods of 50 ms";
}

}  // namespace
