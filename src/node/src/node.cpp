// SPDX-License-Identifier: Apache-2.0
#include "fbsched/node/node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fbsched/node/runtime.hpp"

namespace fbsched::node {

std::string_view to_string(NodeOutcome o) noexcept {
  switch (o) {
    case NodeOutcome::completed:
      return "completed";
    case NodeOutcome::degraded:
      return "degraded";
    case NodeOutcome::diverged:
      return "diverged";
    case NodeOutcome::stopped:
      return "stopped";
    case NodeOutcome::failed:
      return "failed";
  }
  return "?";
}

namespace {
std::int64_t to_ns(double s) {
  // Timeouts of hours are fine; "forever" saturates instead of overflowing.
  if (!(s < 9e9)) return INT64_MAX / 2;
  return static_cast<std::int64_t>(std::max(0.0, s) * 1e9);
}
}  // namespace

NodeContext::NodeContext(NodeRuntime& runtime, transport::Participant& participant, std::string id,
                         msg::ComponentKind kind)
    : runtime_(runtime),
      participant_(participant),
      id_(id),
      status_(participant, std::move(id), kind, runtime.clock(), runtime.options().print_status) {}

bool NodeContext::stop_requested() const noexcept {
  return stop_.stop_requested() || runtime_.stop_flag_.load(std::memory_order_relaxed);
}

Clock& NodeContext::clock() noexcept {
  return runtime_.clock();
}
std::int64_t NodeContext::now() const noexcept {
  return runtime_.clock().now();
}

bool NodeContext::steps_inline_on(std::string_view topic) noexcept {
  return topic != transport::topics::component_status && topic != transport::topics::heartbeat;
}

std::function<void()> NodeContext::wake_callback(std::function<void()> chained, bool inline_ok) {
  std::shared_ptr<Waker> w = runtime_.waker_;
  std::shared_ptr<std::atomic<bool>> pending = pending_;
  std::shared_ptr<NodeRuntime::InlineGate> gate = runtime_.gate_;
  return [w, pending, gate, inline_ok, f = std::move(chained)] {
    if (f) f();
    pending->store(true, std::memory_order_release);
    // Answer on this (the middleware's) thread if the runtime sleeps and
    // allows it; the sleeping runtime is woken only if it has work left.
    if (inline_ok && NodeRuntime::step_inline(*gate)) return;
    w->notify();
  };
}

bool NodeContext::await_impl(bool (*pred_fn)(void*), void* pred_ctx, double timeout_s) {
  const auto pred = [&] { return pred_fn(pred_ctx); };
  if (pred()) return true;
  // One round before the clock: in a composed run the answer is usually one
  // step of another node away, and reading the clock costs more than that.
  if (!runtime_.stop_seen() && !stop_requested()) {
    runtime_.pump(this);
    if (pred()) return true;
  }
  Clock& clock = runtime_.clock();
  const std::int64_t deadline = clock.now() + to_ns(timeout_s);
  for (std::uint32_t round = 0;; ++round) {
    const std::uint64_t seen = runtime_.waker().generation();
    if (pred()) return true;
    // Heartbeats: not on every round of a busy wait, which in a composed run
    // is one plant round trip. The stop flag (one atomic load) is: a stop
    // must end the other nodes within one step.
    if ((round & 63) == 63) runtime_.service();
    if (runtime_.stop_seen() || stop_requested()) return pred();
    const bool busy = runtime_.pump(this);
    if (pred()) return true;
    const std::int64_t now = clock.now();
    if (now >= deadline) return false;
    if (!busy) {
      runtime_.service();
      if (spin_ns_ > 0) {
        // Below 1 us the poll is off; every 64th wait tries the full length again.
        if ((++spin_waits_ & 63) == 0) spin_now_ = spin_ns_;
        if (spin_now_ >= 1000) {
          if (runtime_.waker().spin(seen, std::min(spin_now_, deadline - now))) {
            spin_now_ = spin_ns_;
            continue;
          }
          spin_now_ /= 2;
        }
      }
      clock.wait_until(std::min(deadline, now + runtime_.options().poll_ns), runtime_.waker(),
                       seen);
    }
  }
}

bool NodeContext::retry_until(const std::function<void()>& send,
                              const std::function<bool()>& answered, double period_s,
                              double timeout_s) {
  const std::int64_t deadline = now() + to_ns(timeout_s);
  while (!stop_requested()) {
    send();
    const double left = static_cast<double>(deadline - now()) * 1e-9;
    if (left <= 0) return answered();
    if (await(answered, std::min(period_s, left))) return true;
  }
  return false;
}

bool NodeContext::await_peers(const std::vector<Peer>& peers, double timeout_s) {
  const std::int64_t deadline = now() + to_ns(timeout_s);
  for (const auto& p : peers) {
    const double left = std::max(0.0, static_cast<double>(deadline - now()) * 1e-9);
    if (await(p.present, left)) continue;
    if (stop_requested()) return false;
    missing_peer(p.what, timeout_s, p.detail ? p.detail() : std::string());
  }
  return true;
}

void NodeContext::missing_peer(const std::string& what, double timeout_s,
                               const std::string& detail) {
  status_.set(msg::ComponentState::failed, status_.virtual_time(), "no " + what);
  char t[32];
  std::snprintf(t, sizeof t, "%g", timeout_s);
  throw NodeError("no " + what + " appeared within " + t + " s (domain " +
                  std::to_string(participant_.domain_id()) + ", vendor " + participant_.vendor() +
                  ")" + (detail.empty() ? "" : ": " + detail));
}

bool NodeContext::same_run(std::string_view run_id, std::string_view what) {
  const std::string& ours = participant_.run_id();
  if (ours.empty() || run_id == ours) return true;
  if (foreign_run_++ == 0) {
    first_foreign_ = std::string(what) + " of run '" + std::string(run_id) + "'";
    std::fprintf(stderr, "%s: ignored %s (this is run '%s')\n", id_.c_str(), first_foreign_.c_str(),
                 ours.c_str());
  }
  return false;
}

NodeContext::PeerTable::PeerTable(NodeContext& ctx)
    : self_(ctx.id()),
      reader_(ctx.reader<msg::ComponentStatus>(transport::topics::component_status)) {}

void NodeContext::PeerTable::update() {
  buf_.clear();
  reader_.take(buf_);
  for (auto& s : buf_)
    if (s.info.valid_data && s.data.component_id != self_)
      latest_[s.data.component_id] = std::move(s.data);
}

bool NodeContext::PeerTable::any(msg::ComponentKind kind,
                                 std::initializer_list<msg::ComponentState> states) {
  update();
  for (const auto& [id, s] : latest_)
    if (s.kind == kind && std::find(states.begin(), states.end(), s.state) != states.end())
      return true;
  return false;
}

std::size_t NodeContext::PeerTable::count(std::initializer_list<msg::ComponentKind> kinds) {
  update();
  return static_cast<std::size_t>(std::count_if(latest_.begin(), latest_.end(), [&](const auto& e) {
    return std::find(kinds.begin(), kinds.end(), e.second.kind) != kinds.end();
  }));
}

std::string NodeContext::PeerTable::describe(msg::ComponentKind kind, const std::string& noun) {
  update();
  std::string out;
  for (const auto& [id, s] : latest_)
    if (s.kind == kind) {
      if (!out.empty()) out += ", ";
      out += noun;
      out += " '";
      out += id;
      out += "' ";
      out += to_string(s.state);
    }
  return out.empty() ? "no " + noun + " status heard" : out;
}

bool NodeContext::await_logger_done(PeerTable& peers, double timeout_s) {
  const bool done = await(
      [&] {
        return peers.any(msg::ComponentKind::logger,
                         {msg::ComponentState::stopped, msg::ComponentState::failed});
      },
      timeout_s);
  if (!done && !stop_requested())
    std::fprintf(stderr, "%s: warning: the logger did not confirm the end of the run\n",
                 id_.c_str());
  return done;
}

}  // namespace fbsched::node
