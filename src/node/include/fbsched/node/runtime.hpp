// SPDX-License-Identifier: Apache-2.0
#pragma once
// Drives one or more nodes through their lifecycle on one participant and
// one thread. Distributed, a process runs one node (or one fleet node);
// composed, all four nodes of a run share one runtime over the in-process
// transport, and a node that waits (NodeContext::await) keeps the others
// stepping, so nothing blocks and the run is deterministic.
//
// Nothing here knows about signals or exit codes: stop() is the seam for a
// signal handler (it is async-signal-safe), and run()'s result is mapped to
// an exit code in main.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fbsched/node/clock.hpp"
#include "fbsched/node/node.hpp"

namespace fbsched::node {

struct RuntimeOptions {
  /// Null: SteadyClock::instance().
  Clock* clock = nullptr;
  /// Print `@status` lines on stdout (for fbsched-launch): off when composed.
  bool print_status = true;
  /// How long an idle runtime sleeps when no node names a wake time [ns].
  std::int64_t poll_ns = 20'000'000;
};

struct NodeReport {
  std::string id;
  NodeOutcome outcome = NodeOutcome::completed;
  /// The error (failed), or a problem the node reported (e.g. degraded).
  std::string message;
};

struct RunReport {
  std::vector<NodeReport> nodes;
  [[nodiscard]] bool all_completed() const noexcept;
  [[nodiscard]] bool any_failed() const noexcept;
  [[nodiscard]] bool any_stopped() const noexcept;
  [[nodiscard]] bool any(NodeOutcome o) const noexcept;
};

class NodeRuntime {
 public:
  NodeRuntime(transport::Participant& participant, RuntimeOptions options = {});
  ~NodeRuntime();
  NodeRuntime(const NodeRuntime&) = delete;
  NodeRuntime& operator=(const NodeRuntime&) = delete;

  /// Adds a node; nodes are configured and activated in the order added, so
  /// add the ones others wait for first. The runtime does not own it.
  void add(Node& node);
  /// Runs every node to its end. Never throws for a node's error: that node
  /// is failed, the others are deactivated (aborted) and the report says so.
  RunReport run();
  /// Requests a stop of every node. Async-signal-safe: it only sets a flag.
  void stop() noexcept { stop_flag_.store(true, std::memory_order_relaxed); }

  [[nodiscard]] Clock& clock() noexcept { return *clock_; }
  [[nodiscard]] Waker& waker() noexcept { return *waker_; }
  [[nodiscard]] const RuntimeOptions& options() const noexcept { return options_; }

 private:
  friend class NodeContext;
  enum class Phase : std::uint8_t { added, configured, active, ended };
  struct Slot {
    Node* node = nullptr;
    std::unique_ptr<NodeContext> ctx;
    Phase phase = Phase::added;
    bool in_call = false;
    bool deactivated = false;
    NodeOutcome outcome = NodeOutcome::completed;
    std::int64_t wake_at = 0;
  };
  /// One step of every active node not already in a call; true if any was busy.
  bool pump(const NodeContext* waiting);
  StepStatus step(Slot& s);
  void end(Slot& s, bool aborted);
  void fail(Slot& s, const std::string& what);
  void service();  // stop flag and heartbeats
  [[nodiscard]] bool stop_seen() noexcept;

  transport::Participant& participant_;
  RuntimeOptions options_;
  Clock* clock_;
  // Shared with the readers' callbacks, which middleware threads may call
  // after the runtime is gone (a node's endpoints can outlive it).
  std::shared_ptr<Waker> waker_ = std::make_shared<Waker>();
  std::vector<Slot> slots_;
  std::atomic<bool> stop_flag_{false};
  bool stopping_ = false;
};

}  // namespace fbsched::node
