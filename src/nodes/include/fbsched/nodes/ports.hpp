// SPDX-License-Identifier: Apache-2.0
#pragma once
// The executor's plant and scheduler ports over the transport, for both time
// models. Lockstep ports are request/reply and wait through the node
// context (so a composed process keeps stepping its other nodes); real-time
// ports never wait.

#include <atomic>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/core/lti.hpp"
#include "fbsched/node/node.hpp"
#include "fbsched/sim/acceptance.hpp"
#include "fbsched/sim/plant_host.hpp"
#include "fbsched/sim/ports.hpp"
#include "fbsched/sim/predictor.hpp"

namespace fbsched::nodes {

/// Lockstep plant: each sample is a request answered before virtual time
/// moves on. A request names the last actuation sent on its loop, so the
/// plant applies them in order although no topic is ordered with another.
/// An actuation is held and rides along with the loop's next sample request
/// (one exchange per control job); it goes as an ActuatorCommand of its own
/// only when a second one comes first, and at the end of the run (finish(),
/// flush()).
class LockstepPlantPort final : public sim::PlantPort {
 public:
  LockstepPlantPort(node::NodeContext& ctx, std::uint32_t executor_id, double timeout_s);
  /// Throws NodeError if the plant does not answer within the timeout.
  double sample(std::size_t loop, sim::Time t) override;
  void actuate(std::size_t loop, sim::Time t, double u) override;
  /// Sends the actuations still held, before the run's end is announced.
  void finish(sim::Time) override { flush(); }
  void flush();
  [[nodiscard]] bool connected() const;
  /// The fewest readers matched by any of its writers (--wait-for-observers).
  [[nodiscard]] std::int32_t fewest_readers() const;
  /// Proves both directions carry data before the run: sends probes until
  /// the plant answers one.
  [[nodiscard]] bool handshake(double timeout_s);
  [[nodiscard]] std::uint64_t round_trips() const noexcept { return round_trips_; }
  /// Actuations sent as samples of their own (not carried by a request).
  [[nodiscard]] std::uint64_t actuations_sent() const noexcept { return actuations_sent_; }

 private:
  void grow(std::size_t loop);
  void send(const sim::Actuation& a);
  node::NodeContext& ctx_;
  std::uint32_t id_;
  double timeout_s_;
  transport::Writer<msg::PlantSampleRequest> requests_;
  transport::Writer<msg::ActuatorCommand> actuations_;
  transport::Reader<msg::PlantOutput> outputs_;
  std::vector<std::uint64_t> request_seq_, actuation_seq_;
  std::vector<std::optional<sim::Actuation>> held_;  // per loop: waits for the next request
  std::vector<transport::Sample<msg::PlantOutput>> buf_;
  std::uint64_t round_trips_ = 0, actuations_sent_ = 0;
};

/// Lockstep scheduler: waits a bounded time for the command answering the
/// report, offering every candidate to the acceptance policy once; stops
/// waiting while the scheduler is known to be gone, until it is back.
class LockstepSchedulerPort final : public sim::SchedulerPort {
 public:
  /// `bound`: the schedulers obeyed (empty: any); the handshake waits for one of them.
  LockstepSchedulerPort(node::NodeContext& ctx, std::uint32_t executor_id, double timeout_s,
                        bool send_truth, std::vector<std::string> bound = {});
  sim::Answer decide(const sim::Report& report, sim::CommandAcceptance& accept) override;
  [[nodiscard]] bool connected() const;
  /// The fewest readers matched by any of its writers (--wait-for-observers).
  [[nodiscard]] std::int32_t fewest_readers() const;
  [[nodiscard]] bool handshake(double timeout_s);
  /// Keep waiting the whole timeout for each command even while the scheduler is
  /// known to be gone (a network partition: the run then resumes exactly where it
  /// stopped once the network heals, docs/multi-host.md). Off by default.
  void wait_through_loss(bool on) noexcept { wait_through_loss_ = on; }
  /// A scheduler is matched and alive.
  [[nodiscard]] bool alive() const;
  /// True once each time alive() changed since the last call.
  [[nodiscard]] bool alive_changed();
  [[nodiscard]] std::uint64_t round_trips() const noexcept { return round_trips_; }
  /// Reports sent again because a command writer was lost while we waited.
  [[nodiscard]] std::uint64_t resent() const noexcept { return resent_; }
  /// Equal answers of another bound scheduler to a command already applied.
  [[nodiscard]] std::uint64_t redundant() const noexcept { return redundant_; }

 private:
  node::NodeContext& ctx_;
  std::uint32_t id_;
  double timeout_s_;
  std::vector<std::string> bound_;
  transport::Writer<msg::UtilisationReport> reports_;
  std::optional<transport::Writer<msg::TrueExecutionTimes>> truth_;
  std::atomic<bool> lost_{false};
  // Issue 10: command writers alive, and how often one was lost (the owner may have changed).
  std::atomic<std::int32_t> alive_writers_{0};
  std::atomic<std::uint32_t> owner_changes_{0};
  transport::Reader<msg::PeriodCommand> commands_;
  std::vector<transport::Sample<msg::PeriodCommand>> buf_;
  std::optional<msg::PeriodCommand> last_accepted_;
  std::uint64_t asked_again_ = 0;  // wire seq of the last report sent again
  std::uint64_t round_trips_ = 0, resent_ = 0, redundant_ = 0;
  bool was_alive_ = true;
  bool wait_through_loss_ = false;
};

/// Commands for every executor of a fleet, taken by a thread of its own as
/// they arrive, so their arrival time (hence the decision latency) is exact.
class CommandDesk {
 public:
  explicit CommandDesk(node::NodeContext& ctx);
  ~CommandDesk();
  CommandDesk(const CommandDesk&) = delete;
  CommandDesk& operator=(const CommandDesk&) = delete;
  void add(std::uint32_t id);
  /// The newest command for `id` newer than wire seq `after`, if any.
  [[nodiscard]] std::optional<msg::PeriodCommand> newest(std::uint32_t id, std::uint64_t after);
  /// When the command answering wire seq `seq` arrived, if it did.
  [[nodiscard]] std::optional<std::int64_t> arrival(std::uint32_t id, std::uint64_t seq);
  /// Decision latencies [s] since the last call: command arrival - report sent.
  [[nodiscard]] std::vector<double> latencies();
  [[nodiscard]] std::uint64_t foreign() const noexcept { return foreign_; }
  [[nodiscard]] bool connected() const { return reader_.matched_count() > 0; }

 private:
  void drain();
  struct Mailbox {
    std::optional<msg::PeriodCommand> command;
    std::uint64_t newest_seq = 0;
    std::map<std::uint64_t, std::int64_t> arrivals;
  };
  node::Clock& clock_;
  std::mutex mutex_;
  std::map<std::uint32_t, Mailbox> boxes_;
  std::vector<double> latencies_;
  std::atomic<std::uint64_t> foreign_{0};
  std::atomic<bool> done_{false};
  const std::int64_t started_;
  transport::Reader<msg::PeriodCommand> reader_;
  std::thread thread_;
};

/// Real-time scheduler port: publishes the report and answers with the
/// newest command already received (for an earlier report). Never waits.
class RealtimeSchedulerPort final : public sim::SchedulerPort {
 public:
  /// `period_ns`: T_FS in wall time, the time each answer has.
  RealtimeSchedulerPort(node::Clock& clock, std::uint32_t id,
                        transport::Writer<msg::UtilisationReport>& reports,
                        transport::Writer<msg::TrueExecutionTimes>* truth, CommandDesk& desk,
                        std::int64_t period_ns);
  sim::Answer decide(const sim::Report& r, sim::CommandAcceptance& accept) override;
  /// A decision is missed when its command has not arrived one T_FS after
  /// its report was sent, i.e. when the next report is due.
  void judge(std::int64_t now);
  [[nodiscard]] std::uint64_t missed() const noexcept { return missed_; }
  [[nodiscard]] std::uint64_t reports() const noexcept { return reports_sent_; }
  [[nodiscard]] std::uint64_t write_errors() const noexcept { return write_errors_; }

 private:
  node::Clock& clock_;
  std::uint32_t id_;
  transport::Writer<msg::UtilisationReport>& reports_;
  transport::Writer<msg::TrueExecutionTimes>* truth_;
  CommandDesk& desk_;
  std::int64_t period_ns_;
  std::deque<std::pair<std::uint64_t, std::int64_t>> sent_;  // wire seq, sent at
  std::uint64_t applied_ = 0, missed_ = 0, reports_sent_ = 0, write_errors_ = 0;
};

/// Real-time plant: a sample is the newest state received, predicted to the
/// sampling instant with the loop's model and the actuations sent since the
/// one that state had applied (sim::StatePredictor).
class RealtimePlantPort final : public sim::PlantPort {
 public:
  RealtimePlantPort(node::NodeContext& ctx, std::uint32_t id,
                    const std::vector<config::LoopSpec>& loops, const std::string& qos);
  double sample(std::size_t loop, sim::Time t) override;
  void actuate(std::size_t loop, sim::Time t, double u) override;
  void finish(sim::Time) override {}
  [[nodiscard]] bool connected() const;
  /// Takes what arrived; true once every loop has a state sample (the plant's clock runs).
  [[nodiscard]] bool running();
  /// The wall instant [ns] the plant's clock started from, as the first state sample received
  /// shows it (its send time less its virtual time at SPEED); none before a sample.
  [[nodiscard]] std::optional<std::int64_t> plant_start(double speed) const;
  [[nodiscard]] std::uint64_t write_errors() const noexcept { return write_errors_; }

  /// Staleness of the samples used: the age of the newest state at each sampling
  /// instant [virtual s]; a loop with no state yet counts as infinitely stale.
  struct Staleness {
    double worst = 0.0;      ///< the oldest sample used
    std::uint64_t over = 0;  ///< samples older than the bound
    double first_at = -1.0;  ///< virtual time of the first one over the bound
    std::size_t first_loop = 0;
    double first_age = 0.0;
  };
  void set_staleness_bound(double s) noexcept { max_age_ = s; }
  [[nodiscard]] const Staleness& staleness() const noexcept { return stale_; }

 private:
  void take();
  node::Clock& clock_;
  std::uint32_t id_;
  transport::Reader<msg::PlantOutput> outputs_;
  transport::Writer<msg::ActuatorCommand> actuations_;
  sim::StatePredictor predictor_;
  std::vector<std::uint64_t> seq_;
  std::vector<transport::Sample<msg::PlantOutput>> buf_;
  std::uint64_t write_errors_ = 0;
  std::optional<std::pair<std::int64_t, double>>
      first_;  // the first sample's wall_ns, virtual_time
  double max_age_ = std::numeric_limits<double>::infinity();
  Staleness stale_;
};

}  // namespace fbsched::nodes
