// SPDX-License-Identifier: Apache-2.0
#include "fbsched/node/runtime.hpp"

#include <algorithm>
#include <cstdio>

namespace fbsched::node {

bool RunReport::all_completed() const noexcept {
  return std::all_of(nodes.begin(), nodes.end(),
                     [](const auto& n) { return n.outcome == NodeOutcome::completed; });
}
bool RunReport::any_failed() const noexcept {
  return std::any_of(nodes.begin(), nodes.end(),
                     [](const auto& n) { return n.outcome == NodeOutcome::failed; });
}
bool RunReport::any(NodeOutcome o) const noexcept {
  return std::any_of(nodes.begin(), nodes.end(), [o](const auto& n) { return n.outcome == o; });
}
bool RunReport::any_stopped() const noexcept {
  return std::any_of(nodes.begin(), nodes.end(),
                     [](const auto& n) { return n.outcome == NodeOutcome::stopped; });
}

NodeRuntime::NodeRuntime(transport::Participant& participant, RuntimeOptions options)
    : participant_(participant),
      options_(options),
      clock_(options.clock ? options.clock : &SteadyClock::instance()) {}

NodeRuntime::~NodeRuntime() {
  const std::lock_guard lock(gate_->mutex);
  gate_->open.store(false, std::memory_order_release);
  gate_->runtime = nullptr;
}

namespace {
// Set while this thread steps nodes from a callback: a write inside the step
// can deliver to a reader of the same process on this thread (intra-process
// delivery), and that callback must not step again.
thread_local bool t_stepping_inline = false;
}  // namespace

bool NodeRuntime::step_inline(InlineGate& gate) {
  if (t_stepping_inline || !gate.open.load(std::memory_order_acquire)) return false;
  // Never block a middleware thread: if another thread steps, it or the
  // runtime's thread will see our pending flag.
  std::unique_lock lock(gate.mutex, std::try_to_lock);
  if (!lock.owns_lock() || !gate.open.load(std::memory_order_relaxed) || gate.runtime == nullptr)
    return false;
  t_stepping_inline = true;
  const bool handled = gate.runtime->step_inline_locked();
  t_stepping_inline = false;
  return handled;
}

bool NodeRuntime::step_inline_locked() {
  if (stop_flag_.load(std::memory_order_relaxed)) return false;
  // A bounded number of rounds: a node that stays busy goes to the runtime's thread.
  for (int round = 0; round < 8; ++round) {
    bool any = false;
    for (auto& s : slots_) {
      if (s.phase != Phase::active || s.in_call || s.end_pending) continue;
      if (!s.ctx->pending_->exchange(false, std::memory_order_acq_rel)) continue;
      any = true;
      const StepStatus st = step(s, true);
      if (st == StepStatus::busy) s.ctx->pending_->store(true, std::memory_order_relaxed);
      if (s.end_pending || stopping_) return false;
    }
    if (!any) break;
  }
  for (const auto& s : slots_) {
    if (s.phase != Phase::active) continue;
    if (s.ctx->pending_->load(std::memory_order_acquire)) return false;
    if (s.wake_at > 0 && s.wake_at < gate_->sleeps_until) return false;
  }
  return true;
}

void NodeRuntime::add(Node& node) {
  Slot s;
  s.node = &node;
  slots_.push_back(std::move(s));
}

bool NodeRuntime::stop_seen() noexcept {
  if (!stopping_ && stop_flag_.load(std::memory_order_relaxed)) {
    stopping_ = true;
    for (auto& s : slots_)
      if (s.ctx) s.ctx->stop_.request_stop();
  }
  return stopping_;
}

void NodeRuntime::service() {
  (void)stop_seen();
  for (auto& s : slots_)
    if (s.ctx && s.phase != Phase::ended) s.ctx->status_.beat();
}

void NodeRuntime::fail(Slot& s, const std::string& what) {
  s.outcome = NodeOutcome::failed;
  s.ctx->error_ = what;
  s.ctx->status_.set(msg::ComponentState::failed, s.ctx->status_.virtual_time(), what);
  // One failure ends the run for every node of this runtime.
  stopping_ = true;
  for (auto& o : slots_)
    if (o.ctx) o.ctx->stop_.request_stop();
}

void NodeRuntime::end(Slot& s, bool aborted) {
  if (s.deactivated) return;
  s.deactivated = true;
  s.in_call = true;
  try {
    s.node->deactivate(*s.ctx, aborted);
  } catch (const std::exception& e) {
    if (s.outcome != NodeOutcome::failed) fail(s, e.what());
  }
  // A stop that came while the node ended its run (sending its traces,
  // waiting for the logger) cut that end short: the node stopped.
  if (s.outcome == NodeOutcome::completed && !s.node->stop_is_normal() &&
      stop_flag_.load(std::memory_order_relaxed))
    s.outcome = NodeOutcome::stopped;
  s.in_call = false;
  s.phase = Phase::ended;
}

StepStatus NodeRuntime::step(Slot& s, bool on_callback) {
  // Deactivation may wait (for the logger, for acknowledgments): never on a
  // middleware thread, whose data it may be waiting for.
  const auto finish = [&](bool aborted) {
    if (!on_callback) return end(s, aborted);
    s.end_pending = true;
    s.end_aborted = aborted;
  };
  s.in_call = true;
  StepResult r;
  try {
    r = s.node->step(*s.ctx);
  } catch (const Stopped&) {
    s.in_call = false;
    if (s.outcome != NodeOutcome::failed) s.outcome = NodeOutcome::stopped;
    finish(true);
    return StepStatus::done;
  } catch (const std::exception& e) {
    s.in_call = false;
    fail(s, e.what());
    finish(true);
    return StepStatus::done;
  }
  s.in_call = false;
  s.wake_at = r.status == StepStatus::idle ? r.wake_at : 0;
  if (r.status == StepStatus::done) finish(false);
  return r.status;
}

bool NodeRuntime::pump(const NodeContext* waiting) {
  // Nodes with data (or more work) first; only if none had any, every node
  // once: some wait on matches or timeouts, which raise no data.
  bool busy = false, stepped = false;
  const auto run = [&](Slot& s) {
    const StepStatus st = step(s);
    if (st == StepStatus::busy) s.ctx->pending_->store(true, std::memory_order_relaxed);
    busy = st != StepStatus::idle || busy;
    stepped = true;
  };
  const auto steppable = [&](const Slot& s) {
    return s.ctx.get() != waiting && !s.in_call && s.phase == Phase::active;
  };
  // The clock only if some node waits for a time.
  std::int64_t now = -1;
  for (auto& s : slots_) {
    if (!steppable(s)) continue;
    if (s.wake_at > 0 && now < 0) now = clock_->now();
    const bool due = s.wake_at > 0 && now >= s.wake_at;
    if (s.ctx->pending_->exchange(false, std::memory_order_acq_rel) || due) run(s);
  }
  if (!stepped)
    for (auto& s : slots_)
      if (steppable(s)) {
        s.ctx->pending_->store(false, std::memory_order_relaxed);
        run(s);
      }
  return busy;
}

// Samples of another run that reached this node (issue 10): said once, at the
// end, on a line fbsched-launch repeats.
void NodeRuntime::report_foreign_run(const NodeContext& ctx) const {
  if (ctx.foreign_run_ == 0) return;
  std::fprintf(stderr, "%s: ignored %llu samples from another run (first: %s)\n", ctx.id_.c_str(),
               static_cast<unsigned long long>(ctx.foreign_run_), ctx.first_foreign_.c_str());
  if (options_.print_status) {
    std::printf("@ignored %llu samples from another run (first: %s)\n",
                static_cast<unsigned long long>(ctx.foreign_run_), ctx.first_foreign_.c_str());
    std::fflush(stdout);
  }
}

RunReport NodeRuntime::run() {
  for (auto& s : slots_)
    s.ctx = std::make_unique<NodeContext>(*this, participant_, std::string(s.node->id()),
                                          s.node->kind());
  const auto lifecycle = [&](Phase to, auto&& call) {
    for (auto& s : slots_) {
      if (stop_seen() || s.outcome == NodeOutcome::failed) break;
      s.in_call = true;
      try {
        call(s);
        s.phase = to;
      } catch (const std::exception& e) {
        s.in_call = false;
        fail(s, e.what());
        break;
      }
      s.in_call = false;
    }
  };
  // Held by whoever steps nodes: this thread, except while it sleeps with the gate open.
  std::unique_lock step_lock(gate_->mutex);
  gate_->runtime = this;
  const bool inline_steps = options_.inline_steps && !slots_.empty() &&
                            std::all_of(slots_.begin(), slots_.end(),
                                        [](const Slot& s) { return s.node->steps_inline(); });
  lifecycle(Phase::configured, [](Slot& s) { s.node->configure(*s.ctx); });
  bool all_configured = std::all_of(slots_.begin(), slots_.end(),
                                    [](const Slot& s) { return s.phase == Phase::configured; });
  if (all_configured) lifecycle(Phase::active, [](Slot& s) { s.node->activate(*s.ctx); });

  while (true) {
    for (auto& s : slots_)
      if (s.end_pending && s.phase == Phase::active) {
        s.end_pending = false;
        end(s, s.end_aborted);
      }
    service();
    const bool any_active = std::any_of(slots_.begin(), slots_.end(),
                                        [](const Slot& s) { return s.phase == Phase::active; });
    if (!any_active) break;
    // Nodes that serve until stopped (a scheduler) end with the last node
    // they serve, when there is one: a composed run ends by itself.
    const bool clients = std::any_of(slots_.begin(), slots_.end(),
                                     [](const Slot& s) { return !s.node->stop_is_normal(); });
    const bool clients_active = std::any_of(slots_.begin(), slots_.end(), [](const Slot& s) {
      return !s.node->stop_is_normal() && s.phase == Phase::active;
    });
    if (clients && !clients_active && !stopping_) {
      for (auto& s : slots_)
        if (s.phase == Phase::active) end(s, false);
      continue;
    }
    if (stopping_) {
      for (auto& s : slots_)
        if (s.phase == Phase::active) {
          if (s.outcome != NodeOutcome::failed)
            s.outcome = s.node->stop_is_normal() ? NodeOutcome::completed : NodeOutcome::stopped;
          end(s, !s.node->stop_is_normal());
        }
      continue;
    }
    const std::uint64_t seen = waker_->generation();
    if (pump(nullptr)) continue;
    std::int64_t next = clock_->now() + options_.poll_ns;
    for (const auto& s : slots_)
      if (s.phase == Phase::active && s.wake_at > 0) next = std::min(next, s.wake_at);
    if (inline_steps) {
      gate_->sleeps_until = next;
      gate_->open.store(true, std::memory_order_release);
      step_lock.unlock();
    }
    clock_->wait_until(next, *waker_, seen);
    if (inline_steps) {
      step_lock.lock();
      gate_->open.store(false, std::memory_order_relaxed);
    }
  }
  // Nodes that failed or were never activated still get their abort.
  for (auto& s : slots_) {
    if (s.phase == Phase::configured ||
        (s.phase == Phase::added && s.outcome == NodeOutcome::failed)) {
      if (s.outcome != NodeOutcome::failed) s.outcome = NodeOutcome::stopped;
      end(s, true);
    } else if (s.phase == Phase::added) {
      s.outcome = s.outcome == NodeOutcome::failed ? s.outcome : NodeOutcome::stopped;
    }
  }
  // After a stop the process has 1 s to exit (issue 11): a reader that does
  // not acknowledge the last status (a stuck one) must not hold it longer.
  if (stop_flag_.load(std::memory_order_relaxed))
    for (auto& s : slots_)
      if (s.ctx) s.ctx->status_.set_linger(std::chrono::milliseconds(200));
  RunReport report;
  for (auto& s : slots_) {
    try {
      s.node->shutdown(*s.ctx);
    } catch (const std::exception& e) {
      if (s.outcome != NodeOutcome::failed) fail(s, e.what());
    }
    report_foreign_run(*s.ctx);
    NodeReport r{std::string(s.node->id()), s.outcome, s.ctx->error()};
    if (r.outcome == NodeOutcome::completed)
      if (auto p = s.node->problem()) {
        if (p->outcome == NodeOutcome::degraded || p->outcome == NodeOutcome::diverged)
          r.outcome = p->outcome;
        r.message = std::move(p->message);
      }
    report.nodes.push_back(std::move(r));
  }
  return report;
}

}  // namespace fbsched::node
