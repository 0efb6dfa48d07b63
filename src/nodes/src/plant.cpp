// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/plant.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "fbsched/node/realtime.hpp"
#include "fbsched/wire/wire.hpp"

namespace fbsched::nodes {

PlantNode::PlantNode(const config::Scenario& sc, PlantOptions options)
    : sc_(sc), opt_(std::move(options)) {}

void PlantNode::configure(node::NodeContext& ctx) {
  if (!opt_.realtime) {
    requests_.emplace(ctx.reader<msg::PlantSampleRequest>(transport::topics::plant_sample_request));
    outputs_.emplace(ctx.writer<msg::PlantOutput>(transport::topics::plant_output));
    host_ = std::make_unique<sim::PlantHost>(sc_);
  } else {
    outputs_.emplace(ctx.writer<msg::PlantOutput>(transport::topics::plant_output,
                                                  ctx.participant().qos().profile(opt_.qos)));
  }
  // Real time: the state samples' profile for the actuations too (RealtimePlantPort).
  if (opt_.realtime)
    actuations_.emplace(ctx.reader<msg::ActuatorCommand>(
        transport::topics::actuator_command, ctx.participant().qos().profile(opt_.qos)));
  else
    actuations_.emplace(ctx.reader<msg::ActuatorCommand>(transport::topics::actuator_command));
  time_.emplace(ctx.reader<msg::TimeControl>(transport::topics::time_control));
  trace_.emplace(ctx.writer<msg::PlantTrace>(transport::topics::plant_trace));
  peers_ = std::make_unique<node::NodeContext::PeerTable>(ctx);
}

void PlantNode::activate(node::NodeContext& ctx) {
  started_ = ctx.now();
  if (opt_.realtime && opt_.rt_priority > 0) {
    // Before any run starts: locking the memory takes a while.
    const auto prio = node::enter_realtime(opt_.rt_priority);
    priority_ = prio.text;
    if (!prio.ok())
      std::fprintf(stderr, "%s: --rt-priority: %s\n", opt_.id.c_str(), prio.text.c_str());
  }
  if (opt_.realtime)
    ctx.status().set(msg::ComponentState::ready, 0.0,
                     "real time, " + std::to_string(opt_.rate) + " Hz, QoS " + opt_.qos);
  else
    ctx.status().set(msg::ComponentState::ready, 0.0, std::to_string(sc_.loops.size()) + " loops");
}

void PlantNode::check_start(node::NodeContext& ctx) const {
  if (!any_run_ && static_cast<double>(ctx.now() - started_) * 1e-9 > opt_.start_timeout)
    throw node::NodeError("no executor started a run within " + std::to_string(opt_.start_timeout) +
                          " s");
}

// Lockstep: writes must succeed (a lost trace block fails the logger's run
// anyway); real time: the block is tried again at the next tick.
void PlantNode::publish_grid(bool all, bool must) {
  blocks_.clear();
  if (host_) {
    host_->grid_blocks(msg::kMaxTrace, all, blocks_);
    // A reader matched since the last primer (a monitor) gets one first; after 2 s without its
    // acknowledgment the blocks go anyway (the logger's primer came before the run).
    if (!blocks_.empty()) (void)prime_new_readers(blocks_.front().executor_id, true);
  } else if (sim_) {
    // The grid waits (nothing is lost) until the primer is acknowledged; at the end it goes anyway.
    if (!prime_new_readers(start_->executor_id, false) && !all) return;
    for (std::size_t l = 0; l < sim_->loops(); ++l) {
      sim::cut_grid_blocks(*sim_, start_->executor_id, l, msg::kMaxTrace, all, published_[l],
                           blocks_);
      for (const auto& b : blocks_)
        if (auto st = trace_->write(wire::to_msg(b)); !st) {
          published_[l] = b.first;  // this block and the rest go again at the next tick
          return;
        }
      blocks_.clear();
    }
    return;
  }
  for (const auto& b : blocks_)
    if (auto st = trace_->write(wire::to_msg(b)); !st && must)
      throw node::NodeError("plant trace: " + st.message());
}

node::StepResult PlantNode::step(node::NodeContext& ctx) {
  return opt_.realtime ? step_realtime(ctx) : step_lockstep(ctx);
}

node::StepResult PlantNode::step_lockstep(node::NodeContext& ctx) {
  bool any = false;
  act_buf_.clear();
  actuations_->take(act_buf_);
  for (auto& s : act_buf_) {
    if (!s.info.valid_data || s.data.loop_id >= sc_.loops.size()) continue;
    any = true;
    if (s.data.seq == wire::kProbeSeq)
      probes_[s.data.executor_id].actuation = true;
    else
      host_->on_actuation(wire::from_msg(s.data));
  }
  req_buf_.clear();
  requests_->take(req_buf_);
  for (auto& s : req_buf_) {
    if (!s.info.valid_data || s.data.loop_id >= sc_.loops.size()) continue;
    any = true;
    if (s.data.seq == wire::kProbeSeq)
      probes_[s.data.executor_id].request = true;
    else
      host_->on_request(wire::from_msg(s.data));
  }
  time_buf_.clear();
  time_->take(time_buf_);
  for (const auto& s : time_buf_) {
    if (!s.info.valid_data || !ctx.same_run(s.data.run_id, "run control")) continue;
    any = true;
    const auto& m = s.data;
    if (m.kind == msg::TimeControlKind::run_start) {
      host_->add(m.executor_id);
      any_run_ = true;
    } else if (m.kind == msg::TimeControlKind::run_end ||
               m.kind == msg::TimeControlKind::run_abort) {
      // Every actuation is in by now: the executor sent them before the end.
      host_->end(m.executor_id, kernel::from_seconds(m.virtual_time),
                 m.kind == msg::TimeControlKind::run_end);
      any_run_ = true;
      publish_grid(true, true);
    }
  }
  for (auto& [e, p] : probes_) {
    // Answer the handshake once both topics have carried a probe, and once
    // the logger listens to the grid trace (it must see every point).
    // Then its primer must be acknowledged (wire::kPrimerSeq): the grid's first block must not
    // be what a newly matched reader drops.
    if (p.request && p.actuation && observers_matched() &&
        (!opt_.require_logger || (trace_->matched_count() > 0 && prime_new_readers(e, false)))) {
      msg::PlantOutput m;
      m.executor_id = e;
      m.request_seq = wire::kProbeSeq;
      m.wall_ns = ctx.now();
      if (auto st = outputs_->write(m); !st) throw node::NodeError("plant output: " + st.message());
      p.request = false;
    }
  }
  answers_.clear();
  host_->answer(answers_);
  for (const auto& a : answers_) {
    if (auto st = outputs_->write(wire::to_msg(a, ctx.clock().coarse_now())); !st)
      throw node::NodeError("plant output: " + st.message());
    if (last_time_ == 0.0) ctx.status().set(msg::ComponentState::running, kernel::to_seconds(a.t));
    last_time_ = kernel::to_seconds(a.t);
  }
  publish_grid(false, true);
  ctx.status().progress(last_time_);
  if (opt_.exit_after_run && host_->all_ended()) return node::StepResult::done();
  check_start(ctx);
  return any ? node::StepResult::busy() : node::StepResult::idle();
}

bool PlantNode::observers_matched() {
  if (opt_.observers == 0) return true;
  using K = msg::ComponentKind;
  const auto n = static_cast<std::int32_t>(opt_.observers);
  return trace_->matched_count() >= static_cast<std::int32_t>(peers_->count({K::logger})) + n &&
         outputs_->matched_count() >= static_cast<std::int32_t>(peers_->count({K::executor})) + n;
}

bool PlantNode::prime_new_readers(std::uint32_t executor_id, bool wait) {
  if (!primer_pending_) {
    const std::int32_t n = trace_->matched_count();
    if (n <= primed_readers_) return true;
    if (auto st = trace_->write(wire::plant_trace_primer(executor_id)); !st) {
      if (wait) throw node::NodeError("plant trace: " + st.message());
      return false;
    }
    primer_pending_ = true;
    primer_target_ = n;
    primer_sent_ = std::chrono::steady_clock::now();
  }
  const auto timeout =
      wait ? transport::Duration(std::chrono::seconds(2)) : transport::Duration::zero();
  const bool acked = trace_->wait_for_acknowledgments(timeout).ok();
  // After 2 s, a reader that does not acknowledge (stuck; or no acknowledgments at all, as
  // Cyclone DDS over iceoryx gives its local readers) is not waited for again.
  if (acked || wait || std::chrono::steady_clock::now() - primer_sent_ > std::chrono::seconds(2)) {
    primer_pending_ = false;
    primed_readers_ = primer_target_;
  }
  return acked;
}

node::StepResult PlantNode::step_realtime(node::NodeContext& ctx) {
  if (!start_) {
    // One executor in real time: its run start fixes the shared clock.
    time_buf_.clear();
    time_->take(time_buf_);
    for (const auto& s : time_buf_)
      if (s.info.valid_data && s.data.kind == msg::TimeControlKind::run_start &&
          ctx.same_run(s.data.run_id, "run control"))
        start_ = s.data;
    if (!start_) {
      check_start(ctx);
      return node::StepResult::idle();
    }
    any_run_ = true;
    // Heard after the announced instant (this process stalled, or the announcement was lost and
    // repaired late): the clock starts now, never in the past (it would jump ahead with the old
    // input); the executor paces from this start, which the first state sample shows.
    start_->wall_ns = std::max(start_->wall_ns, ctx.now());
    speed_ = start_->speed > 0.0 ? start_->speed : 1.0;
    sim_ = std::make_unique<sim::PlantSim>(sc_);
    now_at_.assign(sc_.loops.size(), 0);
    applied_.assign(sc_.loops.size(), 0);
    published_.assign(sc_.loops.size(), 0);
    ctx.status().set(msg::ComponentState::running, 0.0, priority_);
  }
  const std::int64_t due =
      start_->wall_ns + static_cast<std::int64_t>(static_cast<double>(tick_ + 1) * 1e9 / opt_.rate);
  const std::int64_t now = ctx.now();
  if (now < due) return node::StepResult::idle(due);
  ++tick_;
  // Ran after the next tick was due: a missed pacing deadline.
  if (static_cast<double>(now - due) * 1e-9 * opt_.rate >= 1.0) ++missed_ticks_;
  const std::uint32_t e = start_->executor_id;
  const kernel::Time end = kernel::from_seconds(sc_.duration);
  const kernel::Time v = std::min(
      end, static_cast<kernel::Time>(static_cast<double>(ctx.now() - start_->wall_ns) * speed_));
  // Actuations take effect at their own virtual time, or now if that has
  // passed; one for a later time waits (with the later ones of its loop).
  act_buf_.clear();
  actuations_->take(act_buf_);
  for (auto& s : act_buf_)
    if (s.info.valid_data && s.data.executor_id == e && s.data.loop_id < sc_.loops.size())
      pending_.emplace((static_cast<std::uint64_t>(s.data.loop_id) << 48) | s.data.seq,
                       std::move(s.data));
  for (auto it = pending_.begin(); it != pending_.end();) {
    const auto l = it->second.loop_id;
    if (kernel::from_seconds(it->second.virtual_time) > v) {
      ++it;
      continue;
    }
    const double late = kernel::to_seconds(v) - it->second.virtual_time;
    worst_delay_ = std::max(worst_delay_, late);
    if (late > opt_.max_actuation_delay && late_actuations_++ == 0) {
      char why[200];
      std::snprintf(why, sizeof why,
                    "real time not held: the actuation of loop %u for t = %.4f s arrived %.1f ms "
                    "late (bound %.1f ms)",
                    l, it->second.virtual_time, late * 1e3, opt_.max_actuation_delay * 1e3);
      ctx.status().set(msg::ComponentState::degraded, kernel::to_seconds(v), why);
    }
    const kernel::Time at =
        std::max(now_at_[l], std::min(v, kernel::from_seconds(it->second.virtual_time)));
    sim_->actuate(l, at, it->second.u.empty() ? 0.0 : it->second.u[0]);
    now_at_[l] = at;
    applied_[l] = it->second.seq;
    it = pending_.erase(it);
  }
  for (std::size_t l = 0; l < sc_.loops.size(); ++l) {
    msg::PlantOutput m;
    m.executor_id = e;
    m.loop_id = static_cast<std::uint32_t>(l);
    const kernel::Time at = std::max(v, now_at_[l]);
    m.virtual_time = kernel::to_seconds(at);
    m.output = {sim_->sample(l, at)};
    m.state = sim_->state(l);     // lets the executor predict to its sampling instant
    m.request_seq = applied_[l];  // ... from the input the plant had here
    now_at_[l] = at;
    m.wall_ns = ctx.now();
    // Best effort by design: the next tick carries a newer state.
    (void)outputs_->write(m);
  }
  publish_grid(false, false);
  last_time_ = kernel::to_seconds(v);
  ctx.status().progress(last_time_);
  time_buf_.clear();
  time_->take(time_buf_);
  for (const auto& s : time_buf_)
    if (s.info.valid_data &&
        (s.data.kind == msg::TimeControlKind::run_end ||
         s.data.kind == msg::TimeControlKind::run_abort) &&
        ctx.same_run(s.data.run_id, "run control"))
      ended_ = true;
  return ended_ ? node::StepResult::done() : node::StepResult::busy();
}

void PlantNode::deactivate(node::NodeContext& ctx, bool aborted) {
  if (sim_) {
    sim_->finish(kernel::from_seconds(sc_.duration));
    // The grid's tail goes now or never: a block the writer refused (its history full of
    // unacknowledged samples, as under packet loss) is tried again for up to 5 s, and what is
    // still unsent is said (the logger then reports its run incomplete).
    const auto unsent = [&] {
      std::size_t n = 0;
      for (std::size_t l = 0; l < sim_->loops(); ++l) n += sim_->recorded(l).size() - published_[l];
      return n;
    };
    (void)ctx.retry_until([&] { publish_grid(true, false); }, [&] { return unsent() == 0; }, 0.02,
                          5.0);
    if (const std::size_t n = unsent(); n > 0)
      std::fprintf(stderr, "%s: %zu grid points of the plant's trace could not be sent\n",
                   opt_.id.c_str(), n);
    last_time_ = sc_.duration;
  }
  // The trace must reach the logger before our writer goes. Its `stopped`
  // status proves it; waiting for acknowledgments instead could stall on a
  // logger that already left (until its participant lease expires).
  // A logger that does not confirm is warned about inside; stopping does not change.
  if (opt_.require_logger && any_run_ && !aborted && !ctx.stop_requested())
    (void)ctx.await_logger_done(*peers_, 15.0);
  if (opt_.realtime && any_run_) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "actuation delay max %.1f ms, %llu over %.1f ms, %llu of %lld ticks missed their "
                  "pacing deadline",
                  worst_delay_ * 1e3, static_cast<unsigned long long>(late_actuations_),
                  opt_.max_actuation_delay * 1e3, static_cast<unsigned long long>(missed_ticks_),
                  static_cast<long long>(tick_));
    ctx.status().set(msg::ComponentState::stopped, last_time_,
                     priority_.empty() ? std::string(text) : std::string(text) + ", " + priority_);
    return;
  }
  ctx.status().set(msg::ComponentState::stopped, last_time_);
}

}  // namespace fbsched::nodes
