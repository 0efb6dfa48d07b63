// SPDX-License-Identifier: Apache-2.0
#pragma once
// A node's lifecycle on the ComponentStatus topic and its Heartbeat, plus
// `@status <state> <virtual time> [text]` lines on stdout for fbsched-launch.

#include <chrono>
#include <cstdint>
#include <string>

#include "fbsched/msg/messages.hpp"
#include "fbsched/node/clock.hpp"
#include "fbsched/transport/transport.hpp"

namespace fbsched::node {

[[nodiscard]] const char* to_string(msg::ComponentState s) noexcept;

class StatusReporter {
 public:
  /// `print`: write `@status` lines on stdout (one node per process).
  StatusReporter(transport::Participant& p, std::string id, msg::ComponentKind kind, Clock& clock,
                 bool print);
  /// Waits (at most 1 s) until every matched reader has acknowledged the last state, so a
  /// component's final `stopped`/`failed` reaches the other hosts even over a lossy link
  /// (the process usually exits right after; docs/multi-host.md).
  ~StatusReporter();
  StatusReporter(const StatusReporter&) = delete;
  StatusReporter& operator=(const StatusReporter&) = delete;

  void set(msg::ComponentState state, double virtual_time, const std::string& text = {});
  /// Records progress; prints a line at most every 100 ms of clock time.
  void progress(double virtual_time, const std::string& text);
  /// The same with no text: the hot path of every node step (no string built).
  void progress(double virtual_time);
  /// Publishes a heartbeat if 200 ms passed since the last (the runtime calls it).
  void beat();
  [[nodiscard]] msg::ComponentState state() const noexcept { return state_; }
  [[nodiscard]] double virtual_time() const noexcept { return virtual_time_; }

  /// How long the destructor waits for the last state to be acknowledged
  /// (1 s; shorter after a stop, which must end the process within 1 s).
  void set_linger(std::chrono::milliseconds d) noexcept { linger_ = d; }

 private:
  std::string id_;
  msg::ComponentKind kind_;
  Clock& clock_;
  bool print_;
  transport::Writer<msg::ComponentStatus> status_;
  std::chrono::milliseconds linger_{1000};
  transport::Writer<msg::Heartbeat> heartbeat_;
  msg::ComponentState state_ = msg::ComponentState::starting;
  double virtual_time_ = 0.0;
  std::int64_t last_print_ = 0, last_beat_ = 0;
  std::uint64_t beats_ = 0;
};

}  // namespace fbsched::node
