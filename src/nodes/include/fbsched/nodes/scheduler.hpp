// SPDX-License-Identifier: Apache-2.0
#pragma once
// The feedback scheduler as a node: a SchedulerHost (one policy per executor
// id) behind the report and command topics. It serves until stopped.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/node/node.hpp"
#include "fbsched/sched/host.hpp"

namespace fbsched::nodes {

struct SchedulerOptions {
  std::string id = "scheduler";
  /// Stop after answering this many reports in total (0: serve until stopped).
  std::uint64_t max_decisions = 0;
  /// Ownership strength of the command writer (exclusive ownership, issue 10):
  /// the executor obeys the strongest live scheduler.
  std::int32_t strength = 100;
  /// A hot standby: reads every report (deep history) and decides as the
  /// primary does; its commands count once it is the strongest one alive.
  bool standby = false;
};

class SchedulerNode final : public node::Node {
 public:
  SchedulerNode(const config::Scenario& sc, const sched::PolicyRegistry& registry,
                SchedulerOptions options);
  [[nodiscard]] std::string_view id() const noexcept override { return opt_.id; }
  [[nodiscard]] msg::ComponentKind kind() const noexcept override {
    return msg::ComponentKind::scheduler;
  }
  void configure(node::NodeContext& ctx) override;
  void activate(node::NodeContext& ctx) override;
  node::StepResult step(node::NodeContext& ctx) override;
  void deactivate(node::NodeContext& ctx, bool aborted) override;
  [[nodiscard]] bool stop_is_normal() const noexcept override { return true; }
  /// step() never waits: it answers on the middleware thread that delivered the request.
  [[nodiscard]] bool steps_inline() const noexcept override { return true; }
  [[nodiscard]] std::uint64_t decisions() const noexcept { return host_ ? host_->decisions() : 0; }

 private:
  void publish(node::NodeContext& ctx, const std::vector<sched::Decision>& ds);
  void aggregate(node::NodeContext& ctx);
  void repeat(const sched::Decision& d);

  const config::Scenario& sc_;
  const sched::PolicyRegistry& registry_;
  SchedulerOptions opt_;
  std::unique_ptr<sched::SchedulerHost> host_;
  std::optional<transport::Reader<msg::UtilisationReport>> reports_;
  std::optional<transport::Reader<msg::TrueExecutionTimes>> truths_;
  std::optional<transport::Writer<msg::PeriodCommand>> commands_;
  std::vector<transport::Sample<msg::UtilisationReport>> rbuf_;
  std::vector<transport::Sample<msg::TrueExecutionTimes>> tbuf_;
  // The last command sent per executor: a report sent again (the executor's
  // owner changed) gets it again, byte for byte.
  std::map<std::uint32_t, msg::PeriodCommand> last_sent_;
  std::uint64_t answered_again_ = 0;
  std::vector<sched::Decision> decided_;
  bool running_ = false;
  double last_time_ = 0.0;
  // Fleet-wide status once a second: decisions per second and the
  // scheduler's own share of the latency (report sent -> command sent).
  std::int64_t window_start_ = 0;
  std::uint64_t window_decisions_ = 0;
  std::vector<double> window_latency_;
  std::string aggregate_;
};

/// Percentile (0..100) of a sample, by nearest rank; NaN if empty.
[[nodiscard]] double percentile(std::vector<double> v, double p);

}  // namespace fbsched::nodes
