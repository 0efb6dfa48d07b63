// SPDX-License-Identifier: Apache-2.0
#pragma once
// The control-task executor as a node, for both time models. It hosts one
// sim::Executor (lockstep), or a fleet of them (real time), each with its
// own executor id, scenario and seed, sharing this node's endpoints.
//
// The time model is a pacer plus a kind of port:
// - lockstep: request/reply ports; the pacer moves virtual time one window a
//   step, as fast as the peers answer, or at `speed` x the wall clock;
// - real time: ports that never wait (newest command, predicted plant
//   state); the pacer follows the wall clock at `speed`.
// Command acceptance (sim::CommandAcceptance) is the same object in both.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/node/node.hpp"
#include "fbsched/node/pacer.hpp"
#include "fbsched/nodes/ports.hpp"
#include "fbsched/nodes/trace_publisher.hpp"
#include "fbsched/sched/policy.hpp"
#include "fbsched/sim/executor.hpp"
#include "fbsched/sim/plant_sim.hpp"

namespace fbsched::nodes {

enum class TimeModel : std::uint8_t { lockstep, realtime };

struct ExecutorOptions {
  std::string id = "executor";
  TimeModel time = TimeModel::lockstep;
  /// Executor ids first_id .. first_id + executors - 1 (real time: a fleet).
  std::uint32_t first_id = 1;
  std::uint32_t executors = 1;
  /// Virtual seconds per wall second. Lockstep: 0 runs as fast as the peers
  /// allow. Real time: 1 is real time.
  double speed = 0.0;
  /// Real time: wall step of the pacer [s].
  double step = 0.001;
  /// Real time: "local" (the plant in this process, exact) or "dds".
  std::string plant = "dds";
  /// Real time: QoS profile of the plant's state samples.
  std::string plant_qos = "sample_realtime";
  /// Lockstep: wall wait for each command [s] and for each plant answer [s].
  double scheduler_timeout = 1.0;
  /// Lockstep: wait scheduler_timeout for each command even while the scheduler is
  /// known to be gone (--on-scheduler-loss wait), instead of falling back at once.
  bool wait_through_loss = false;
  double plant_timeout = 5.0;
  /// Wait for the peers at start [s]; real time: 0 starts without a scheduler.
  double peer_timeout = 15.0;
  /// A logger records the run: wait for it at start and for it to finish.
  bool require_logger = true;
  /// Hold the run start until this many outside readers (monitors: readers of
  /// fbsched/time_control that are not the deployment's plants and loggers)
  /// have matched, for at most peer_timeout (docs/topics.md, "Integrate with fbsched").
  std::uint32_t observers = 0;
  /// Keep the kernel's job log (jobs.csv).
  bool log_jobs = true;
  /// Real time: per-executor outputs under out/executor-<id>/, fleet.csv, latency.csv.
  std::filesystem::path out;
  /// Real time: listen this long at start for live executors using our ids [s].
  double collision_window = 1.5;
  /// Real time: spread the executors' FS phases over one T_FS.
  bool stagger = true;
  /// Real time: invocations in a row without a command before the fallback.
  std::uint32_t fallback_after = 5;
  /// Obey only commands from these schedulers (PeriodCommand.scheduler_id); empty: any,
  /// i.e. the writer that owns the command instance (issue 10).
  std::vector<std::string> bound_schedulers{};
  /// Real time, the bounds of an honest run (docs/realtime.md, "When real time
  /// does not hold"): passing one makes the run degraded. The pacer's lag behind
  /// the wall clock [wall s]; the age of a plant sample when a job uses it [virtual s].
  double max_lag = 0.004;
  double max_staleness = 0.01;
  /// Real time with a DDS plant: the run starts this long after its start is
  /// announced, and the executor paces only once the plant's samples arrive [s].
  double start_lead = 0.1;
  /// Real time with a DDS plant: the virtual CPU runs this far ahead of the wall clock, so each
  /// actuation, stamped with its virtual instant, reaches the plant before that instant and is
  /// applied at it (docs/realtime.md, "Actuation lead") [virtual s]; 0: in step with the clock.
  double actuation_lead = 0.002;
  /// Real time: SCHED_FIFO priority of the pacing thread, with memory locked
  /// (node::enter_realtime); 0: the normal scheduler.
  int rt_priority = 0;
};

class ExecutorNode final : public node::Node {
 public:
  /// `scenarios`: one per executor, or one for all (cycled); executor k of a
  /// fleet of more than one gets seed + k.
  ExecutorNode(std::vector<config::Scenario> scenarios, const sched::PolicyRegistry& registry,
               ExecutorOptions options);
  ~ExecutorNode() override;
  [[nodiscard]] std::string_view id() const noexcept override { return opt_.id; }
  [[nodiscard]] msg::ComponentKind kind() const noexcept override {
    return msg::ComponentKind::executor;
  }
  void configure(node::NodeContext& ctx) override;
  void activate(node::NodeContext& ctx) override;
  node::StepResult step(node::NodeContext& ctx) override;
  void deactivate(node::NodeContext& ctx, bool aborted) override;
  void shutdown(node::NodeContext& ctx) override;
  /// Diverged or degraded, from the executors' verdicts (the worst of a fleet).
  [[nodiscard]] std::optional<Problem> problem() const override;

  /// Executor k's record (after the run).
  [[nodiscard]] const sim::ExecutorRecord& record(std::size_t k = 0) const;

 private:
  struct Instance;
  void check_collisions(node::NodeContext& ctx);
  void start_lockstep(node::NodeContext& ctx);
  void start_realtime(node::NodeContext& ctx);
  /// --wait-for-observers: appends the wait for the outside readers to `peers`.
  void add_observers_peer(std::vector<node::NodeContext::Peer>& peers);
  /// What a missing logger left behind: matched trace readers, its last state.
  std::string logger_detail(const TracePublisher& traces);
  /// Writes the trace primers and waits until every matched reader acknowledged them
  /// (wire::kPrimerSeq), at most kPrimerWait (or `timeout_s`), then warns and goes on;
  /// false on a stop.
  bool prime_traces(node::NodeContext& ctx, TracePublisher& traces, double timeout_s);
  static constexpr double kPrimerWait = 2.0;
  void end_lockstep(node::NodeContext& ctx, bool aborted);
  void end_realtime(node::NodeContext& ctx, bool aborted);
  void write_fleet_outputs(node::NodeContext& ctx);
  [[nodiscard]] std::string fleet_text(const char* head) const;
  void publish_time(msg::TimeControl tc, const char* what, bool must);

  std::vector<config::Scenario> scenarios_;
  const sched::PolicyRegistry& registry_;
  ExecutorOptions opt_;
  node::NodeContext* ctx_ = nullptr;
  std::unique_ptr<node::Pacer> pacer_;
  std::vector<std::unique_ptr<Instance>> fleet_;
  std::optional<transport::Writer<msg::UtilisationReport>> reports_;
  std::optional<transport::Writer<msg::TrueExecutionTimes>> truth_;
  std::optional<transport::Writer<msg::TimeControl>> time_;
  std::unique_ptr<CommandDesk> desk_;
  std::unique_ptr<node::NodeContext::PeerTable> peers_;
  std::int64_t start_wall_ = 0, run_wall_ = 0, last_print_ = 0;
  double horizon_ = 0.0;
  std::vector<double> all_latencies_, window_latencies_;
  std::uint64_t decisions_before_ = 0;
  /// Real time: the pacer's lag behind the wall clock (worst, steps over the bound).
  std::int64_t worst_lag_ = 0;
  std::uint64_t late_steps_ = 0;
  /// Steps that ran after the next one was due (a missed pacing deadline), of all steps.
  std::uint64_t missed_steps_ = 0, steps_ = 0;
  std::string priority_;  ///< what --rt-priority got
  void degrade(double t, const std::string& why);
};

}  // namespace fbsched::nodes
