// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared pieces of the node tests: the paper scenario, an in-process
// participant per test, a status log, and a scheduler node whose answers the
// test scripts (it can fall silent or lose its command writer).

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/node/node.hpp"
#include "fbsched/transport/transport.hpp"
#include "fbsched/wire/wire.hpp"

namespace fbsched::test {

inline config::Scenario paper() {
  return config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                               "deploy/scenarios/paper.yaml");
}

/// Domain ids 150.. are this suite's own (composed runs use 0.. from a counter).
inline transport::Participant inproc(std::uint32_t domain) {
  transport::ParticipantOptions po;
  po.vendor = "inproc";
  po.domain_id = domain;
  po.name = "node-test";
  return transport::Participant(po);
}

inline transport::QosProfile keep_all(transport::QosProfile q) {
  q.history = transport::History::keep_all;
  return q;
}

/// Every ComponentStatus sample published on a domain, in order.
class StatusLog {
 public:
  explicit StatusLog(transport::Participant& p)
      : reader_(p.create_reader<msg::ComponentStatus>(
            transport::topics::component_status,
            keep_all(p.qos().for_topic(transport::topics::component_status)))) {}
  /// Takes what arrived and returns everything so far.
  const std::vector<msg::ComponentStatus>& all() {
    std::vector<transport::Sample<msg::ComponentStatus>> buf;
    reader_.take(buf);
    for (auto& s : buf)
      if (s.info.valid_data) log_.push_back(std::move(s.data));
    return log_;
  }
  /// Index of the first status of `id` in `state` whose message contains `text`; -1 if none.
  long find(const std::string& id, msg::ComponentState state, const std::string& text = {}) {
    const auto& l = all();
    for (std::size_t i = 0; i < l.size(); ++i)
      if (l[i].component_id == id && l[i].state == state &&
          l[i].message.find(text) != std::string::npos)
        return static_cast<long>(i);
    return -1;
  }
  std::size_t count(const std::string& id, msg::ComponentState state) {
    std::size_t n = 0;
    for (const auto& s : all()) n += s.component_id == id && s.state == state ? 1 : 0;
    return n;
  }

 private:
  transport::Reader<msg::ComponentStatus> reader_;
  std::vector<msg::ComponentStatus> log_;
};

/// A command answering `report` (same executor id and wire seq) with `periods`.
inline msg::PeriodCommand answer(const msg::UtilisationReport& report,
                                 std::vector<double> periods) {
  msg::PeriodCommand c;
  c.executor_id = report.executor_id;
  c.seq = report.seq;
  c.periods = std::move(periods);
  c.report_wall_ns = report.wall_ns;
  c.policy = "scripted";
  return c;
}

/// Stands in for the scheduler: answers start-up probes like SchedulerNode,
/// and each real report with what `script` returns. While `present(j)` is
/// false for a report j (from 0), its command writer does not exist at all
/// (the scheduler is lost); `silent(j)` keeps the writer but answers nothing.
class ScriptedScheduler final : public node::Node {
 public:
  using Script = std::function<std::vector<msg::PeriodCommand>(const msg::UtilisationReport&)>;
  explicit ScriptedScheduler(Script script) : script_(std::move(script)) {}
  std::function<bool(std::uint64_t)> present = [](std::uint64_t) { return true; };
  std::function<bool(std::uint64_t)> silent = [](std::uint64_t) { return false; };
  bool answer_probes = true;
  /// Wire seqs of every report received, probes (0) included.
  std::vector<std::uint64_t> received;

  [[nodiscard]] std::string_view id() const noexcept override { return "scheduler"; }
  [[nodiscard]] msg::ComponentKind kind() const noexcept override {
    return msg::ComponentKind::scheduler;
  }
  [[nodiscard]] bool stop_is_normal() const noexcept override { return true; }
  void configure(node::NodeContext& ctx) override {
    reports_.emplace(ctx.reader<msg::UtilisationReport>(
        transport::topics::utilisation_report,
        keep_all(ctx.participant().qos().for_topic(transport::topics::utilisation_report))));
    commands_.emplace(ctx.writer<msg::PeriodCommand>(transport::topics::period_command));
  }
  void activate(node::NodeContext& ctx) override {
    ctx.status().set(msg::ComponentState::ready, 0.0, "scripted");
  }
  node::StepResult step(node::NodeContext& ctx) override {
    buf_.clear();
    reports_->take(buf_);
    for (const auto& s : buf_) {
      if (!s.info.valid_data) continue;
      const auto& r = s.data;
      received.push_back(r.seq);
      const auto j = wire::from_wire_seq(r.seq);
      if (!j) {
        if (answer_probes && commands_)
          (void)commands_->write(wire::probe_answer(r, "scripted", 0, "scripted"));
        continue;
      }
      if (!present(*j)) {
        commands_.reset();
        continue;
      }
      if (!commands_)
        commands_.emplace(ctx.writer<msg::PeriodCommand>(transport::topics::period_command));
      if (silent(*j)) continue;
      for (const auto& c : script_(r))
        if (auto st = commands_->write(c); !st) throw node::NodeError(st.message());
    }
    return buf_.empty() ? node::StepResult::idle() : node::StepResult::busy();
  }
  void deactivate(node::NodeContext& ctx, bool) override {
    ctx.status().set(msg::ComponentState::stopped, 0.0);
  }

 private:
  Script script_;
  std::optional<transport::Reader<msg::UtilisationReport>> reports_;
  std::optional<transport::Writer<msg::PeriodCommand>> commands_;
  std::vector<transport::Sample<msg::UtilisationReport>> buf_;
};

/// Wall time of `f` [ms].
template <class F>
double wall_ms(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace fbsched::test
