// SPDX-License-Identifier: Apache-2.0
#pragma once
// The logger as a node: a TraceAssembler fed from the trace topics. It
// streams the trace files and events.csv as the pieces come in (in order,
// in blocks of whole records) and keeps summary.json up to date, marked
// incomplete, until every piece the executor announced is in; then the
// summary of the whole run (the same bytes as the in-process runner).

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/core/trajectory.hpp"
#include "fbsched/node/node.hpp"
#include "fbsched/report/csv.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/report/trace_files.hpp"
#include "fbsched/sim/simulate.hpp"
#include "fbsched/sim/trace.hpp"

namespace fbsched::nodes {

struct LoggerOptions {
  std::string id = "logger";
  /// Output directory; empty keeps the result in memory only (benchmarks).
  std::filesystem::path out;
  /// The executor whose run is recorded.
  std::uint32_t executor_id = 1;
  /// After the run's end, how long to wait for missing trace pieces [s].
  double drain_timeout = 10.0;
  /// How long to wait for a run to start [s].
  double start_timeout = 60.0;
  /// summary.json's provenance: the program, and how the run is executed.
  std::string program = "fbsched-logger";
  std::string execution = "distributed";
};

class LoggerNode final : public node::Node {
 public:
  /// `fs_task`: whether the run has an FS task (the policy is invoked).
  LoggerNode(const config::Scenario& sc, bool fs_task, LoggerOptions options);
  [[nodiscard]] std::string_view id() const noexcept override { return opt_.id; }
  [[nodiscard]] msg::ComponentKind kind() const noexcept override {
    return msg::ComponentKind::logger;
  }
  void configure(node::NodeContext& ctx) override;
  void activate(node::NodeContext& ctx) override;
  node::StepResult step(node::NodeContext& ctx) override;
  void deactivate(node::NodeContext& ctx, bool aborted) override;
  void shutdown(node::NodeContext& ctx) override;
  /// Degraded or diverged, from the run's verdict.
  [[nodiscard]] std::optional<Problem> problem() const override;
  /// The run's result, once the logger completed.
  [[nodiscard]] const std::optional<sim::RunResult>& result() const noexcept { return result_; }
  /// The same, moved out (result() is empty afterwards).
  [[nodiscard]] std::optional<sim::RunResult> take_result() noexcept { return std::move(result_); }

 private:
  /// `virtual_time` nullopt: the event has none (a middleware callback's).
  void event(const std::string& component, const std::string& what,
             std::optional<double> virtual_time);
  /// Writes what is in, in order, up to the first missing piece; `all`: the
  /// grid's last point too (held back while the run goes: a diverged run's end cuts it).
  void stream(bool all);
  /// Every whole record to the kernel, and summary.json (incomplete) rewritten.
  void checkpoint(const std::string& reason);
  void write_events();
  [[nodiscard]] std::string stop_reason(node::NodeContext& ctx) const;

  const config::Scenario& sc_;
  LoggerOptions opt_;
  sim::TraceAssembler assembler_;
  bool fs_task_;
  std::optional<transport::Reader<msg::PlantTrace>> grid_;
  std::optional<transport::Reader<msg::InvocationRecord>> invocations_;
  std::optional<transport::Reader<msg::JobStatistics>> windows_;
  std::optional<transport::Reader<msg::JobEventBatch>> jobs_;
  std::optional<transport::Reader<msg::TimeControl>> time_;
  std::optional<transport::Reader<msg::ComponentStatus>> statuses_;
  std::optional<transport::Reader<msg::Heartbeat>> heartbeats_;
  // Liveliness and deadline events arrive on middleware threads.
  struct Event {
    double wall;                         // since the logger started [s]
    std::optional<double> virtual_time;  // [s]
    std::string component, what;
  };
  mutable std::mutex events_mutex_;
  std::vector<Event> events_;
  report::RunContext context_;
  std::int64_t t0_ = 0, end_seen_ = 0;
  bool listening_ = false, started_ = false;
  struct Seen {
    std::int64_t last = 0;
    double virtual_time = 0.0;
    bool lost = false;
  };
  std::map<std::string, Seen> seen_;
  std::optional<sim::RunResult> result_;
  /// The first `degraded` status of a component other than the executor: when, who and why.
  std::optional<std::pair<double, std::string>> degraded_;
  node::Clock* clock_ = nullptr;
  // The streamed outputs and how far each has got.
  std::optional<report::TraceFiles> files_;
  std::optional<report::CsvWriter> events_csv_;
  std::size_t grid_written_ = 0, windows_written_ = 0;
  std::uint64_t invocations_written_ = 0, batches_written_ = 0;
  std::unique_ptr<core::Trajectory> target_;
  std::int64_t last_checkpoint_ = 0, checkpoint_every_ = 0;
  double checkpoint_progress_ = -1.0;
};

}  // namespace fbsched::nodes
