// SPDX-License-Identifier: Apache-2.0
#pragma once
// The scheduler host: one policy per executor id (keyed), restart and replay
// detection, truth paired with reports, and decision statistics. The
// in-process runner (sim::LocalScheduler) and the scheduler node both wrap
// it, so an observation is built in exactly one place. Pure: no clock (the
// caller passes times), no I/O, no DDS.

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "fbsched/sched/policy.hpp"

namespace fbsched::sched {

/// One executor's utilisation report, as the host sees it.
struct HostReport {
  std::uint32_t executor_id = 0;
  /// j, the invocation index, from 0.
  std::uint64_t seq = 0;
  double time = 0.0;  ///< virtual time [s]
  double measured_utilisation = 0.0;
  std::vector<double> periods;  ///< h_i(j-1) [s]
  /// When the executor sent it, on its clock [ns]: orders a restarted
  /// executor's reports (a lower seq sent later) against replays (sent earlier).
  std::int64_t sent_ns = 0;
  /// Measured mean execution times of the control tasks' completed jobs [s] (0: none).
  std::vector<double> exec_times;
  /// Nominal utilisation of the non-control load in its current mode.
  double load_utilisation = 0.0;
};

/// The true execution times for report `seq` (only for needs_truth() policies).
struct HostTruth {
  std::uint32_t executor_id = 0;
  std::uint64_t seq = 0;
  std::vector<double> control_exec;
  double others_utilisation = 0.0;
};

/// The host's answer to one report.
struct Decision {
  std::uint32_t executor_id = 0;
  std::uint64_t seq = 0;        ///< j of the report answered
  std::vector<double> periods;  ///< h_i(j) [s]
  double eta = 1.0;             ///< periods[0] / report periods[0] (1 if undefined)
  std::int64_t report_sent_ns = 0;
  /// The newest report was sent again (same seq, same send time: the executor's
  /// command owner changed, issue 10): send the command already sent for it
  /// once more. `periods` is empty; nothing was decided.
  bool repeat = false;
};

class SchedulerHost {
 public:
  /// Creates one policy to check the spec. Throws PolicyError.
  SchedulerHost(const PolicyRegistry& registry, PolicySpec spec);

  [[nodiscard]] bool needs_truth() const noexcept { return needs_truth_; }
  /// False for open loop: the executor runs no FS task, so nothing reports.
  [[nodiscard]] bool invoked() const noexcept { return invoked_; }
  [[nodiscard]] const PolicySpec& spec() const noexcept { return spec_; }

  /// Appends to `out` the decisions this report makes possible: its own (at
  /// once, or once its truth is in), none for a replay or a duplicate. A seq
  /// at or below the last one answered for that executor but sent later is a
  /// new run of that executor: its policy is reset.
  void on_report(HostReport report, std::vector<Decision>& out);
  /// Truth for a report; appends the decision it completes, if any.
  void on_truth(HostTruth truth, std::vector<Decision>& out);

  /// Executors whose last report was sent within `within_ns` before `now_ns`.
  [[nodiscard]] std::size_t executors_alive(std::int64_t now_ns, std::int64_t within_ns) const;
  [[nodiscard]] std::size_t executors() const noexcept { return executors_.size(); }
  [[nodiscard]] std::uint64_t decisions() const noexcept { return decisions_; }
  /// Reports ignored as replays or duplicates, and executor restarts seen.
  [[nodiscard]] std::uint64_t ignored() const noexcept { return ignored_; }
  [[nodiscard]] std::uint64_t restarts() const noexcept { return restarts_; }
  /// Reports sent again and answered with a repeat (Decision::repeat).
  [[nodiscard]] std::uint64_t repeats() const noexcept { return repeats_; }

 private:
  struct PerExecutor {
    std::unique_ptr<Policy> policy;
    bool answered = false;
    std::uint64_t last_seq = 0;  // j of the last report accepted
    std::int64_t last_sent = 0;
    std::map<std::uint64_t, HostReport> waiting;  // reports awaiting truth
    std::map<std::uint64_t, HostTruth> truth;     // truth awaiting reports
  };
  PerExecutor& executor(std::uint32_t id);
  void decide(PerExecutor& x, const HostReport& r, const Truth* truth, std::vector<Decision>& out);

  const PolicyRegistry& registry_;
  PolicySpec spec_;
  std::unique_ptr<Policy> spare_;  // the checking instance, kept for the first executor
  bool needs_truth_ = false;
  bool invoked_ = true;
  std::map<std::uint32_t, PerExecutor> executors_;
  std::uint64_t decisions_ = 0, ignored_ = 0, restarts_ = 0, repeats_ = 0;
};

}  // namespace fbsched::sched
