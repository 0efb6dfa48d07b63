// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/logger.hpp"

#include <cmath>

#include "fbsched/report/csv.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/wire/wire.hpp"

namespace fbsched::nodes {
namespace {

// Heartbeats come every 200 ms; a second of silence names the lost component.
constexpr std::int64_t kSilence = 1'000'000'000;

}  // namespace

LoggerNode::LoggerNode(const config::Scenario& sc, bool fs_task, LoggerOptions options)
    : sc_(sc), opt_(std::move(options)), assembler_(sc, fs_task) {}

void LoggerNode::event(const std::string& component, const std::string& what,
                       std::optional<double> virtual_time) {
  const double wall = static_cast<double>(clock_->now() - t0_) * 1e-9;
  const std::lock_guard lock(events_mutex_);
  events_.push_back({wall, virtual_time, component, what});
}

void LoggerNode::write_events() const {
  report::CsvWriter c(opt_.out / "events.csv");
  c.text("wall_s").text("virtual_s").text("component").text("event").end();
  const std::lock_guard lock(events_mutex_);
  for (const auto& e : events_) {
    // Microseconds, as before: the wall clock is not more exact than that.
    c.number(std::round(e.wall * 1e6) / 1e6);
    if (e.virtual_time)
      c.number(std::round(*e.virtual_time * 1e6) / 1e6);
    else
      c.missing();
    c.text(e.component).text(e.what).end();
  }
  c.close();
}

void LoggerNode::configure(node::NodeContext& ctx) {
  clock_ = &ctx.clock();
  t0_ = ctx.now();
  context_.program = opt_.program;
  context_.execution = opt_.execution;
  context_.vendor = ctx.participant().vendor();
  context_.domain = ctx.participant().domain_id();
  context_.started = std::chrono::system_clock::now();
  grid_.emplace(ctx.reader<msg::PlantTrace>(transport::topics::plant_trace));
  invocations_.emplace(ctx.reader<msg::InvocationRecord>(transport::topics::invocation_record));
  windows_.emplace(ctx.reader<msg::JobStatistics>(transport::topics::job_statistics));
  jobs_.emplace(ctx.reader<msg::JobEventBatch>(transport::topics::job_events));
  time_.emplace(ctx.reader<msg::TimeControl>(transport::topics::time_control));
  statuses_.emplace(ctx.reader<msg::ComponentStatus>(transport::topics::component_status));
  heartbeats_.emplace(ctx.reader<msg::Heartbeat>(
      transport::topics::heartbeat, {.on_event = [this](const transport::StatusEvent& e) {
        if (e.kind == transport::EventKind::liveliness_changed)
          event("heartbeat",
                "liveliness changed: " + std::to_string(e.alive_count) + " alive, " +
                    std::to_string(e.not_alive_count) + " not alive",
                std::nullopt);
        else if (e.kind == transport::EventKind::deadline_missed)
          event("heartbeat", "a component missed its heartbeat deadline", std::nullopt);
      }}));
}

void LoggerNode::activate(node::NodeContext& ctx) {
  ctx.status().set(msg::ComponentState::starting, 0.0, "writing to " + opt_.out.string());
}

node::StepResult LoggerNode::step(node::NodeContext& ctx) {
  // Ready means: every trace reader has matched its writer (docs/deploy.md).
  if (!listening_ && grid_->matched_count() > 0 && invocations_->matched_count() > 0 &&
      windows_->matched_count() > 0 && jobs_->matched_count() > 0 && time_->matched_count() > 0) {
    listening_ = true;
    ctx.status().set(msg::ComponentState::ready, 0.0, "listening");
  }
  const std::uint32_t e = opt_.executor_id;
  std::size_t got = 0;
  {
    std::vector<transport::Sample<msg::PlantTrace>> buf;
    got += grid_->take(buf);
    for (const auto& s : buf)
      if (s.info.valid_data && s.data.executor_id == e && s.data.loop_id < sc_.loops.size())
        assembler_.add(wire::from_msg(s.data));
  }
  {
    std::vector<transport::Sample<msg::InvocationRecord>> buf;
    got += invocations_->take(buf);
    for (const auto& s : buf) {
      if (!s.info.valid_data || s.data.executor_id != e) continue;
      auto v = wire::from_msg(s.data);
      if (v.outcome != sim::Invocation::Outcome::applied)
        event("executor", "fallback at invocation " + std::to_string(v.seq) + " (no valid command)",
              kernel::to_seconds(v.t));
      assembler_.add(std::move(v));
    }
  }
  {
    std::vector<transport::Sample<msg::JobStatistics>> buf;
    got += windows_->take(buf);
    for (const auto& s : buf)
      if (s.info.valid_data && s.data.executor_id == e) assembler_.add(wire::from_msg(s.data));
  }
  {
    std::vector<transport::Sample<msg::JobEventBatch>> buf;
    got += jobs_->take(buf);
    for (const auto& s : buf)
      if (s.info.valid_data && s.data.executor_id == e) assembler_.add(wire::from_msg(s.data));
  }
  {
    std::vector<transport::Sample<msg::TimeControl>> buf;
    got += time_->take(buf);
    for (const auto& s : buf) {
      if (!s.info.valid_data || s.data.executor_id != e) continue;
      if (s.data.kind == msg::TimeControlKind::run_start) {
        started_ = true;
        context_.speed = s.data.speed;
        context_.run_id = s.data.run_id;
        ctx.status().set(msg::ComponentState::running, 0.0);
      } else if (s.data.kind == msg::TimeControlKind::run_end) {
        assembler_.end(wire::run_end(s.data));
        end_seen_ = ctx.now();
      } else if (s.data.kind == msg::TimeControlKind::run_abort) {
        throw node::NodeError("the executor aborted the run: " + s.data.message);
      }
    }
  }
  {
    std::vector<transport::Sample<msg::ComponentStatus>> buf;
    got += statuses_->take(buf);
    for (const auto& s : buf)
      if (s.info.valid_data && s.data.component_id != ctx.id()) {
        // The executor's verdict arrives with its run end; what another
        // component found (e.g. a real-time plant's late actuations) only here.
        if (s.data.state == msg::ComponentState::degraded &&
            s.data.kind != msg::ComponentKind::executor && !degraded_)
          degraded_ = std::pair(s.data.virtual_time, s.data.component_id + ": " + s.data.message);
        event(s.data.component_id,
              std::string(node::to_string(s.data.state)) + (s.data.message.empty() ? "" : ": ") +
                  s.data.message,
              s.data.virtual_time);
      }
  }
  {
    std::vector<transport::Sample<msg::Heartbeat>> buf;
    got += heartbeats_->take(buf);
    const std::int64_t now = ctx.now();
    for (const auto& s : buf) {
      if (!s.info.valid_data || s.data.component_id == ctx.id()) continue;
      auto& c = seen_[s.data.component_id];
      if (c.lost) event(s.data.component_id, "heartbeat is back", s.data.virtual_time);
      c = {now, s.data.virtual_time, false};
    }
    for (auto& [name, c] : seen_)
      if (!c.lost && now - c.last > kSilence) {
        c.lost = true;
        event(name, "lost: no heartbeat for 1 s", c.virtual_time);
      }
  }
  ctx.status().progress(assembler_.progress());
  if (assembler_.complete()) return node::StepResult::done();
  if (assembler_.ended() && static_cast<double>(ctx.now() - end_seen_) * 1e-9 > opt_.drain_timeout)
    throw node::NodeError("the run ended but its traces are incomplete after " +
                          std::to_string(opt_.drain_timeout) + " s: " + assembler_.missing());
  if (!started_ && !assembler_.ended() &&
      static_cast<double>(ctx.now() - t0_) * 1e-9 > opt_.start_timeout)
    throw node::NodeError("no run started within " + std::to_string(opt_.start_timeout) + " s");
  return got > 0 ? node::StepResult::busy() : node::StepResult::idle();
}

std::optional<node::Node::Problem> LoggerNode::problem() const {
  if (!result_ || result_->summary.verdict.valid()) return std::nullopt;
  const auto& v = result_->summary.verdict;
  return Problem{v.kind == sim::Verdict::Kind::diverged ? node::NodeOutcome::diverged
                                                        : node::NodeOutcome::degraded,
                 "the run is not valid (" + std::string(sim::to_string(v.kind)) + "): " + v.reason};
}

void LoggerNode::shutdown(node::NodeContext&) {
  // No middleware thread may call back into a node that is going away.
  heartbeats_.reset();
  statuses_.reset();
}

void LoggerNode::deactivate(node::NodeContext& ctx, bool aborted) {
  if (aborted || !assembler_.complete()) {
    if (ctx.error().empty())
      ctx.status().set(msg::ComponentState::stopped, 0.0, "stopped before the run ended");
    return;
  }
  result_ = assembler_.result();
  if (degraded_)
    result_->summary.verdict.mark(sim::Verdict::Kind::degraded, degraded_->first,
                                  degraded_->second);
  if (!opt_.out.empty()) {
    // A write that fails (a full disk) fails the logger, naming the file.
    report::write_outputs(*result_, opt_.out, context_);
    write_events();
  }
  ctx.status().set(msg::ComponentState::stopped, sc_.duration, "wrote " + opt_.out.string());
}

}  // namespace fbsched::nodes
