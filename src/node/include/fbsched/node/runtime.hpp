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
#include <mutex>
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
  /// Let middleware threads step nodes that allow it (Node::steps_inline())
  /// while this runtime sleeps; off: every step runs on the runtime's thread.
  bool inline_steps = true;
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
    /// A step on a middleware thread ended the node: the runtime's thread deactivates it.
    bool end_pending = false;
    bool end_aborted = false;
    NodeOutcome outcome = NodeOutcome::completed;
    std::int64_t wake_at = 0;
  };
  /// Lets a middleware thread step the nodes while the runtime's thread
  /// sleeps (every node steps_inline()). Whoever steps nodes holds `mutex`;
  /// the runtime's thread releases it only while it sleeps with `open` set.
  /// Shared with the readers' callbacks, which may outlive the runtime.
  struct InlineGate {
    std::mutex mutex;
    std::atomic<bool> open{false};
    NodeRuntime* runtime = nullptr;  ///< null once the runtime is gone
    std::int64_t sleeps_until = 0;   ///< when the sleeping runtime wakes by itself
  };
  /// From a data callback: steps the nodes with data on the calling thread if
  /// the gate is open and free. True if that handled everything, false if the
  /// runtime's thread must wake (gate closed or busy, or work left for it).
  static bool step_inline(InlineGate& gate);
  bool step_inline_locked();
  /// One step of every active node not already in a call; true if any was busy.
  bool pump(const NodeContext* waiting);
  StepStatus step(Slot& s, bool on_callback = false);
  void end(Slot& s, bool aborted);
  void fail(Slot& s, const std::string& what);
  void service();  // stop flag and heartbeats
  void report_foreign_run(const NodeContext& ctx) const;
  [[nodiscard]] bool stop_seen() noexcept;

  transport::Participant& participant_;
  RuntimeOptions options_;
  Clock* clock_;
  // Shared with the readers' callbacks, which middleware threads may call
  // after the runtime is gone (a node's endpoints can outlive it).
  std::shared_ptr<Waker> waker_ = std::make_shared<Waker>();
  std::shared_ptr<InlineGate> gate_ = std::make_shared<InlineGate>();
  std::vector<Slot> slots_;
  std::atomic<bool> stop_flag_{false};
  bool stopping_ = false;
};

}  // namespace fbsched::node
