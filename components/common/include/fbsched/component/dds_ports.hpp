#pragma once
// The executor's ports over DDS, in lockstep: each plant sample and each FS
// invocation is a request answered before virtual time moves on.

#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include "fbsched/sim/executor.hpp"
#include "fbsched/sim/ports.hpp"
#include "fbsched/transport/transport.hpp"

namespace fbsched::component {

/// The wire messages for an executor's report (wire seq = report seq + 1),
/// stamped with the sender's clock now.
[[nodiscard]] msg::UtilisationReport report_message(std::uint32_t executor_id,
                                                    const sim::Report& r);
[[nodiscard]] msg::TrueExecutionTimes truth_message(std::uint32_t executor_id,
                                                    const sim::Report& r);

/// Plant samples and actuations. A sample request names the last actuation
/// sent on its loop, so the plant applies them in order although DDS does not
/// order one topic against another.
class DdsPlantPort final : public sim::PlantPort {
 public:
  DdsPlantPort(transport::Participant& p, std::uint32_t executor_id, double timeout_s);
  /// Throws std::runtime_error if the plant does not answer within the timeout.
  double sample(std::size_t loop, sim::Time t) override;
  void actuate(std::size_t loop, sim::Time t, double u) override;
  /// The component announces the end on fbsched/time_control.
  void finish(sim::Time) override {}
  [[nodiscard]] bool connected() const;
  /// Proves both directions carry data before the run: a volatile reader can
  /// miss the first samples sent just after discovery. Sends probes (seq 0 on
  /// the request and actuation topics) until the plant answers one.
  [[nodiscard]] bool handshake(double timeout_s);
  [[nodiscard]] std::uint64_t round_trips() const noexcept { return round_trips_; }

 private:
  std::uint32_t id_;
  double timeout_s_;
  transport::Writer<msg::PlantSampleRequest> requests_;
  transport::Writer<msg::ActuatorCommand> actuations_;
  transport::Reader<msg::PlantOutput> outputs_;
  std::vector<std::uint64_t> request_seq_, actuation_seq_;
  std::vector<transport::Sample<msg::PlantOutput>> buf_;
  std::uint64_t round_trips_ = 0;
};

/// Reports and commands. Waits a bounded time for the command whose seq
/// matches the report; refuses (and counts) commands that are invalid, stale
/// or duplicated; and stops waiting while the scheduler is known to be gone
/// (no matched command writer, or liveliness lost) until one is back.
class DdsSchedulerPort final : public sim::SchedulerPort {
 public:
  DdsSchedulerPort(transport::Participant& p, std::uint32_t executor_id, double timeout_s,
                   bool send_truth);
  /// The executor whose validate() and count_rejected() judge candidates.
  void attach(sim::Executor& ex) { executor_ = &ex; }
  std::optional<sim::Command> decide(const sim::Report& report) override;
  [[nodiscard]] bool connected() const;
  /// Before the run: sends probe reports (seq 0) until the scheduler answers
  /// one, which proves both directions carry data (docs/transport.md).
  [[nodiscard]] bool handshake(double timeout_s);
  /// A scheduler is matched and alive.
  [[nodiscard]] bool alive() const;
  /// True once each time alive() changed since the last call.
  [[nodiscard]] bool degraded_changed();
  [[nodiscard]] std::uint64_t round_trips() const noexcept { return round_trips_; }

 private:
  std::uint32_t id_;
  double timeout_s_;
  bool send_truth_;
  sim::Executor* executor_ = nullptr;
  transport::Writer<msg::UtilisationReport> reports_;
  std::optional<transport::Writer<msg::TrueExecutionTimes>> truth_;
  std::atomic<bool> lost_{false};
  transport::Reader<msg::PeriodCommand> commands_;
  std::vector<transport::Sample<msg::PeriodCommand>> buf_;
  std::uint64_t round_trips_ = 0;
  bool was_alive_ = true;
};

}  // namespace fbsched::component
