// SPDX-License-Identifier: Apache-2.0
#pragma once
// A component as a lifecycle node (after rclcpp's LifecycleNode):
//
//   configure -> activate -> step ... step -> deactivate -> shutdown
//
// configure() creates the endpoints and validates its settings; activate()
// waits for the peers and runs the start protocol; step() does one bounded
// piece of work and returns; deactivate() runs the end protocol (or the
// abort) and flushes; shutdown() releases everything. The NodeRuntime calls
// them; a node never loops forever, reads no signal and decides no exit code.
//
// Errors: every lifecycle call may throw NodeError (or any std::exception);
// the runtime then marks the node failed, publishes that, and still calls
// deactivate(aborted) and shutdown().

#include <atomic>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include "fbsched/msg/messages.hpp"
#include "fbsched/node/clock.hpp"
#include "fbsched/node/status.hpp"
#include "fbsched/transport/transport.hpp"

namespace fbsched::node {

/// The node layer's one error type: what() is meant for the user.
class NodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown by a wait inside step() that a stop cut short (a lockstep plant
/// sample): the runtime ends the node as stopped, not failed.
class Stopped : public std::runtime_error {
 public:
  Stopped() : std::runtime_error("stopped") {}
};

enum class StepStatus : std::uint8_t {
  busy,  ///< did work; step again at once
  idle,  ///< nothing to do: step again when data arrives or at wake_at
  done   ///< finished: the runtime deactivates the node
};

struct StepResult {
  StepStatus status = StepStatus::idle;
  /// idle: step again no later than this (clock ns); 0 = the runtime's poll period.
  std::int64_t wake_at = 0;
  static StepResult busy() { return {StepStatus::busy, 0}; }
  static StepResult idle(std::int64_t wake_at = 0) { return {StepStatus::idle, wake_at}; }
  static StepResult done() { return {StepStatus::done, 0}; }
};

/// How a node ended.
enum class NodeOutcome : std::uint8_t {
  completed,  ///< ran to its end
  degraded,   ///< ran to its end, but its result is not to be trusted (see the message)
  diverged,   ///< the run stopped tracking and ended early (see the message)
  stopped,    ///< a stop was requested before the end
  failed      ///< an error ended it (see NodeContext::error())
};
[[nodiscard]] std::string_view to_string(NodeOutcome o) noexcept;

class NodeRuntime;

/// What a node gets from the runtime: participant, clock, status, stop token
/// and the one way to wait (await), which in a composed process keeps the
/// other nodes stepping while this one waits.
class NodeContext {
 public:
  NodeContext(NodeRuntime& runtime, transport::Participant& participant, std::string id,
              msg::ComponentKind kind);

  [[nodiscard]] transport::Participant& participant() noexcept { return participant_; }
  [[nodiscard]] Clock& clock() noexcept;
  [[nodiscard]] std::int64_t now() const noexcept;
  [[nodiscard]] StatusReporter& status() noexcept { return status_; }
  [[nodiscard]] const std::string& id() const noexcept { return id_; }
  [[nodiscard]] std::stop_token stop_token() const noexcept { return stop_.get_token(); }
  /// A stop was requested: of this node, or of the whole runtime (a signal),
  /// seen at once, also by a node that waits outside await (its deactivate).
  [[nodiscard]] bool stop_requested() const noexcept;

  /// Whether a reader of `topic` may step nodes inside its callback: not for the topics every
  /// node writes itself (status, heartbeat). Cyclone DDS delivers a write to a reader of the
  /// same process on the writer's thread and makes that reader's listener wait until its
  /// running callback returns: a status write inside the status reader's own callback waited
  /// for itself for ever (a real-time plant hung, 3 of 20 runs on an idle machine).
  [[nodiscard]] static bool steps_inline_on(std::string_view topic) noexcept;
  /// A reader whose data wakes the runtime.
  template <transport::Message T>
  transport::Reader<T> reader(std::string_view topic, transport::ReaderOptions options = {}) {
    return reader<T>(topic, participant_.qos().for_topic(topic), std::move(options));
  }
  template <transport::Message T>
  transport::Reader<T> reader(std::string_view topic, const transport::QosProfile& qos,
                              transport::ReaderOptions options = {}) {
    options.on_data_available =
        wake_callback(std::move(options.on_data_available), steps_inline_on(topic));
    return participant_.create_reader<T>(topic, qos, std::move(options));
  }
  template <transport::Message T>
  transport::Writer<T> writer(std::string_view topic, transport::WriterOptions options = {}) {
    return participant_.create_writer<T>(topic, std::move(options));
  }
  template <transport::Message T>
  transport::Writer<T> writer(std::string_view topic, const transport::QosProfile& qos,
                              transport::WriterOptions options = {}) {
    return participant_.create_writer<T>(topic, qos, std::move(options));
  }

  /// Waits until pred() holds, `timeout_s` passes or a stop is requested;
  /// returns pred(). The only blocking call a node makes: composed, it steps
  /// the other nodes meanwhile.
  template <class Pred>
  bool await(Pred&& pred, double timeout_s) {
    // A function pointer and a context, not a std::function: this is the
    // hot path of every lockstep round trip.
    using P = std::remove_reference_t<Pred>;
    return await_impl([](void* p) { return static_cast<bool>((*static_cast<P*>(p))()); },
                      const_cast<void*>(static_cast<const void*>(std::addressof(pred))), timeout_s);
  }
  /// Before an await sleeps, it polls for its answer for up to `ns` of wall
  /// time (default 0): a request/reply node whose peer answers in tens of
  /// microseconds then skips the wake-up of a sleeping thread. Adaptive: a
  /// poll that saw no answer halves the next one (a loaded host answers late,
  /// and polling then only takes the CPU the peer needs); one that did restores it.
  void set_spin_before_sleep(std::int64_t ns) noexcept { spin_ns_ = spin_now_ = ns; }
  /// Until `answered()`: calls `send()` every `period_s`, for at most `timeout_s`.
  bool retry_until(const std::function<void()>& send, const std::function<bool()>& answered,
                   double period_s, double timeout_s);

  /// One required peer: what to call it in the error, and when it is there.
  struct Peer {
    std::string what;
    std::function<bool()> present;
    /// Optional: what was there when the peer is reported missing (matched
    /// readers, the peer's last state), appended to the error.
    std::function<std::string()> detail = {};
  };
  /// Waits for every peer in turn, sharing one timeout. The first missing one
  /// sets the node failed ("no <what>") and throws NodeError naming it, the
  /// timeout, the domain and the vendor. Returns false (no error) on a stop.
  bool await_peers(const std::vector<Peer>& peers, double timeout_s);
  /// What await_peers does for a missing peer: sets the node failed and throws.
  [[noreturn]] void missing_peer(const std::string& what, double timeout_s,
                                 const std::string& detail = {});

  /// The newest state of every other component, from the status topic.
  class PeerTable {
   public:
    explicit PeerTable(NodeContext& ctx);
    /// Takes waiting status samples.
    void update();
    /// A component of `kind` (other than ourselves) is in one of `states`.
    [[nodiscard]] bool any(msg::ComponentKind kind,
                           std::initializer_list<msg::ComponentState> states);
    /// How many components (other than ourselves) of these kinds have a status.
    [[nodiscard]] std::size_t count(std::initializer_list<msg::ComponentKind> kinds);
    /// "logger 'logger' ready" for each component of `kind` heard from, or
    /// "no <noun> status heard": for missing-peer messages.
    [[nodiscard]] std::string describe(msg::ComponentKind kind, const std::string& noun);

   private:
    std::string self_;
    transport::Reader<msg::ComponentStatus> reader_;
    std::vector<transport::Sample<msg::ComponentStatus>> buf_;
    std::map<std::string, msg::ComponentStatus> latest_;
  };
  /// Waits until a logger reports stopped or failed (proof it has every
  /// trace sample, so our writers may go). Warns on stderr after `timeout_s`.
  bool await_logger_done(PeerTable& peers, double timeout_s);

  /// Why the node failed, if it did.
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

  /// Run isolation (issue 10): the run this node belongs to (the participant's
  /// --run-id; empty: none, every run is ours).
  [[nodiscard]] const std::string& run_id() const noexcept { return participant_.run_id(); }
  /// True if a sample naming run `run_id` (e.g. TimeControl.run_id) belongs to
  /// our run. Otherwise it is counted, the first one logged with `what`, and
  /// the caller ignores it; the runtime reports the count at the end
  /// (`@ignored` line, which fbsched-launch repeats).
  [[nodiscard]] bool same_run(std::string_view run_id, std::string_view what);
  [[nodiscard]] std::uint64_t foreign_run_samples() const noexcept { return foreign_run_; }

 private:
  friend class NodeRuntime;
  /// `inline_ok`: the callback may step the nodes on the middleware's thread (see steps_inline_on).
  std::function<void()> wake_callback(std::function<void()> chained, bool inline_ok = true);
  bool await_impl(bool (*pred)(void*), void* ctx, double timeout_s);
  NodeRuntime& runtime_;
  transport::Participant& participant_;
  std::string id_;
  StatusReporter status_;
  std::stop_source stop_;
  std::string error_;
  std::int64_t spin_ns_ = 0, spin_now_ = 0;
  std::uint32_t spin_waits_ = 0;
  std::uint64_t foreign_run_ = 0;
  std::string first_foreign_;
  // Set by this node's readers when data arrives (any thread): the runtime
  // steps nodes with data first, so a composed round trip steps one node.
  std::shared_ptr<std::atomic<bool>> pending_ = std::make_shared<std::atomic<bool>>(true);
};

class Node {
 public:
  virtual ~Node() = default;
  /// Component id on the status topic, e.g. "executor".
  [[nodiscard]] virtual std::string_view id() const noexcept = 0;
  [[nodiscard]] virtual msg::ComponentKind kind() const noexcept = 0;
  virtual void configure(NodeContext& ctx) = 0;
  virtual void activate(NodeContext& ctx) = 0;
  virtual StepResult step(NodeContext& ctx) = 0;
  /// `aborted`: a stop or an error ended the run early.
  virtual void deactivate(NodeContext& ctx, bool aborted) = 0;
  virtual void shutdown(NodeContext&) {}
  /// A node that serves until told to stop (a scheduler, a plant kept
  /// running) completes, rather than stops, on a stop request.
  [[nodiscard]] virtual bool stop_is_normal() const noexcept { return false; }
  /// step() never waits (no await, no blocking write): the runtime may then
  /// run it on the middleware thread that delivered the data, while its own
  /// thread sleeps, and the answer leaves without a thread hand-off
  /// (docs/transport.md, "Answering inside the listener"). Lifecycle calls
  /// always stay on the runtime's thread.
  [[nodiscard]] virtual bool steps_inline() const noexcept { return false; }
  /// What a node that completed has to say about its result: degraded or
  /// diverged, and why.
  struct Problem {
    NodeOutcome outcome = NodeOutcome::degraded;
    std::string message;
  };
  /// Called once the node ended, to decide its outcome beyond the lifecycle
  /// (e.g. a run that degraded). Default: none.
  [[nodiscard]] virtual std::optional<Problem> problem() const { return std::nullopt; }
};

}  // namespace fbsched::node
