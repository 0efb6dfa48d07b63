// SPDX-License-Identifier: Apache-2.0
#pragma once
// The plant simulator as a node, for both time models:
// - lockstep: a PlantHost answers each sample request once the actuations it
//   names are applied (one PlantSim per executor id);
// - real time: one executor's PlantSim, paced by the wall clock from that
//   executor's run start, publishing each loop's state at `rate`.
// Either way the grid record goes to the logger as PlantTrace blocks.

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/node/node.hpp"
#include "fbsched/sim/plant_host.hpp"
#include "fbsched/sim/plant_sim.hpp"

namespace fbsched::nodes {

struct PlantOptions {
  std::string id = "plant";
  /// End once every executor that started a run has ended it.
  bool exit_after_run = true;
  /// Answer the handshake only once a logger listens; wait for it at the end.
  bool require_logger = true;
  /// Fail if no executor starts a run within this long [s].
  double start_timeout = 60.0;
  bool realtime = false;
  /// Real time: state samples per wall second.
  double rate = 1000.0;
  /// Real time: QoS profile of the state samples.
  std::string qos = "sample_realtime";
  /// Real time: an actuation applied later than this after its own virtual
  /// time makes the run degraded [virtual s] (docs/realtime.md).
  double max_actuation_delay = 0.004;
  /// Real time: SCHED_FIFO priority of the pacing thread (node::enter_realtime); 0: none.
  int rt_priority = 0;
  /// Lockstep, --wait-for-observers N: answer the handshake only once the grid-trace and
  /// output writers also matched N outside readers (the executor's wait covers its own writers).
  std::uint32_t observers = 0;
};

class PlantNode final : public node::Node {
 public:
  PlantNode(const config::Scenario& sc, PlantOptions options);
  [[nodiscard]] std::string_view id() const noexcept override { return opt_.id; }
  [[nodiscard]] msg::ComponentKind kind() const noexcept override {
    return msg::ComponentKind::plant;
  }
  void configure(node::NodeContext& ctx) override;
  void activate(node::NodeContext& ctx) override;
  node::StepResult step(node::NodeContext& ctx) override;
  void deactivate(node::NodeContext& ctx, bool aborted) override;
  [[nodiscard]] bool stop_is_normal() const noexcept override { return true; }
  /// step() never waits: it answers on the middleware thread that delivered the request.
  [[nodiscard]] bool steps_inline() const noexcept override { return true; }

 private:
  node::StepResult step_lockstep(node::NodeContext& ctx);
  node::StepResult step_realtime(node::NodeContext& ctx);
  void publish_grid(bool all, bool must);
  void check_start(node::NodeContext& ctx) const;

  const config::Scenario& sc_;
  PlantOptions opt_;
  std::optional<transport::Reader<msg::PlantSampleRequest>> requests_;
  std::optional<transport::Reader<msg::ActuatorCommand>> actuations_;
  std::optional<transport::Reader<msg::TimeControl>> time_;
  std::optional<transport::Writer<msg::PlantOutput>> outputs_;
  std::optional<transport::Writer<msg::PlantTrace>> trace_;
  std::unique_ptr<node::NodeContext::PeerTable> peers_;
  std::vector<transport::Sample<msg::PlantSampleRequest>> req_buf_;
  std::vector<transport::Sample<msg::ActuatorCommand>> act_buf_;
  std::vector<transport::Sample<msg::TimeControl>> time_buf_;
  std::vector<sim::SampleAnswer> answers_;
  std::vector<sim::GridBlock> blocks_;
  std::int64_t started_ = 0;
  bool any_run_ = false;
  double last_time_ = 0.0;
  // Real time: how late actuations were applied after their own virtual time.
  double worst_delay_ = 0.0;
  std::uint64_t late_actuations_ = 0;
  std::uint64_t missed_ticks_ = 0;  // ticks that ran after the next one was due
  std::string priority_;            // what --rt-priority got

  // Lockstep.
  std::unique_ptr<sim::PlantHost> host_;
  struct Probes {
    bool actuation = false, request = false;
  };
  /// Trace primers (wire::kPrimerSeq): true once every reader the grid writer has matched
  /// acknowledged one. A reader matched since (a monitor joins) gets a new primer before the
  /// next block. `wait`: up to 2 s for the acknowledgment; otherwise none (try again later).
  bool prime_new_readers(std::uint32_t executor_id, bool wait);
  /// --wait-for-observers: the grid-trace and output writers matched the outside readers too.
  bool observers_matched();
  std::int32_t primed_readers_ = 0, primer_target_ = 0;
  bool primer_pending_ = false;
  std::chrono::steady_clock::time_point primer_sent_{};
  std::map<std::uint32_t, Probes> probes_;

  // Real time.
  std::optional<msg::TimeControl> start_;
  double speed_ = 1.0;
  std::unique_ptr<sim::PlantSim> sim_;
  std::vector<kernel::Time> now_at_;
  std::vector<std::uint64_t> applied_;  // per loop: the last actuation applied (its seq)
  std::vector<std::size_t> published_;
  std::map<std::uint64_t, msg::ActuatorCommand> pending_;
  std::int64_t tick_ = 0;
  bool ended_ = false;
};

}  // namespace fbsched::nodes
