// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fbsched/wire/wire.hpp"

namespace fbsched::nodes {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

SchedulerNode::SchedulerNode(const config::Scenario& sc, const sched::PolicyRegistry& registry,
                             SchedulerOptions options)
    : sc_(sc), registry_(registry), opt_(std::move(options)) {}

void SchedulerNode::configure(node::NodeContext& ctx) {
  // Fails early on an unknown policy or a bad table.
  host_ = std::make_unique<sched::SchedulerHost>(registry_, sc_.scheduler.policy);
  // Every report, even one the owner answered before this scheduler took it:
  // a standby's policy state must follow the primary's exactly.
  const auto deep = [&](std::string_view topic) {
    auto q = ctx.participant().qos().for_topic(topic);
    if (q.history == transport::History::keep_last) q.depth = std::max(q.depth, 64);
    return q;
  };
  reports_.emplace(ctx.reader<msg::UtilisationReport>(transport::topics::utilisation_report,
                                                      deep(transport::topics::utilisation_report)));
  if (host_->needs_truth())
    truths_.emplace(ctx.reader<msg::TrueExecutionTimes>(
        transport::topics::true_execution_times, deep(transport::topics::true_execution_times)));
  // Exclusive ownership (issue 10): the executor takes the strongest live writer's samples.
  auto q = ctx.participant().qos().for_topic(transport::topics::period_command);
  q.ownership_strength = opt_.strength;
  commands_.emplace(ctx.writer<msg::PeriodCommand>(transport::topics::period_command, q));
}

void SchedulerNode::activate(node::NodeContext& ctx) {
  window_start_ = ctx.now();
  ctx.status().set(msg::ComponentState::ready, 0.0,
                   "policy " + host_->spec().name + (opt_.standby ? ", standby" : "") +
                       ", strength " + std::to_string(opt_.strength));
}

void SchedulerNode::publish(node::NodeContext& ctx, const std::vector<sched::Decision>& ds) {
  for (const auto& d : ds) {
    if (d.repeat) {
      repeat(d);
      continue;
    }
    const auto c = wire::to_msg(d, host_->spec().name, ctx.now(), opt_.id);
    if (auto st = commands_->write(c); !st)
      throw node::NodeError("period command: " + st.message());
    last_sent_.insert_or_assign(d.executor_id, c);
    ++window_decisions_;
    if (d.report_sent_ns > 0)
      window_latency_.push_back(static_cast<double>(c.wall_ns - d.report_sent_ns) * 1e-9);
  }
}

// The executor sent its newest report again: the owner of its commands changed
// (e.g. the primary died and this standby owns them now), and the answer this
// scheduler sent before the change was not taken. The same sample once more.
void SchedulerNode::repeat(const sched::Decision& d) {
  const auto it = last_sent_.find(d.executor_id);
  if (it == last_sent_.end() || it->second.seq != wire::to_wire_seq(d.seq)) return;
  if (auto st = commands_->write(it->second); !st)
    throw node::NodeError("period command: " + st.message());
  if (answered_again_++ == 0)
    std::fprintf(stderr, "%s: report %llu of executor %u sent again: answered again\n",
                 opt_.id.c_str(), static_cast<unsigned long long>(d.seq), d.executor_id);
}

void SchedulerNode::aggregate(node::NodeContext& ctx) {
  const std::int64_t now = ctx.now();
  if (now - window_start_ < 1'000'000'000) return;
  char text[200];
  std::snprintf(
      text, sizeof text,
      "%zu executors alive, %.0f decisions/s, report to command p50 %.0f us p99 %.0f us, %llu "
      "decisions",
      host_->executors_alive(now, 1'000'000'000),
      static_cast<double>(window_decisions_) / (static_cast<double>(now - window_start_) * 1e-9),
      percentile(window_latency_, 50) * 1e6, percentile(window_latency_, 99) * 1e6,
      static_cast<unsigned long long>(host_->decisions()));
  aggregate_ = text;
  window_start_ = now;
  window_decisions_ = 0;
  window_latency_.clear();
}

node::StepResult SchedulerNode::step(node::NodeContext& ctx) {
  aggregate(ctx);
  bool any = false;
  decided_.clear();
  if (truths_) {
    tbuf_.clear();
    truths_->take(tbuf_);
    for (auto& s : tbuf_)
      if (s.info.valid_data)
        if (auto t = wire::from_msg(s.data)) host_->on_truth(std::move(*t), decided_);
    any = !tbuf_.empty();
  }
  rbuf_.clear();
  reports_->take(rbuf_);
  for (auto& s : rbuf_) {
    if (!s.info.valid_data) continue;
    any = true;
    if (!running_) {
      ctx.status().set(msg::ComponentState::running, s.data.virtual_time);
      running_ = true;
    }
    auto r = wire::from_msg(s.data);
    if (!r) {  // an executor's start-up probe: echo it, decide nothing
      if (auto st =
              commands_->write(wire::probe_answer(s.data, host_->spec().name, ctx.now(), opt_.id));
          !st)
        throw node::NodeError("probe answer: " + st.message());
      continue;
    }
    last_time_ = std::max(last_time_, r->time);
    host_->on_report(std::move(*r), decided_);
  }
  publish(ctx, decided_);
  if (!decided_.empty())
    // Progress (virtual time) at most every 100 ms; the aggregate changes once a second.
    ctx.status().progress(last_time_, aggregate_.empty()
                                          ? std::to_string(host_->decisions()) + " decisions"
                                          : aggregate_);
  if (opt_.max_decisions > 0 && host_->decisions() >= opt_.max_decisions)
    return node::StepResult::done();
  return any ? node::StepResult::busy() : node::StepResult::idle();
}

void SchedulerNode::deactivate(node::NodeContext& ctx, bool) {
  ctx.status().set(msg::ComponentState::stopped, last_time_,
                   std::to_string(host_ ? host_->decisions() : 0) + " decisions, " +
                       std::to_string(answered_again_) + " answered again");
}

}  // namespace fbsched::nodes
