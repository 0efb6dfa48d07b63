// SPDX-License-Identifier: Apache-2.0
#include "fbsched/node/status.hpp"

#include <chrono>
#include <cstdio>

namespace fbsched::node {

const char* to_string(msg::ComponentState s) noexcept {
  switch (s) {
    case msg::ComponentState::starting:
      return "starting";
    case msg::ComponentState::ready:
      return "ready";
    case msg::ComponentState::running:
      return "running";
    case msg::ComponentState::degraded:
      return "degraded";
    case msg::ComponentState::stopping:
      return "stopping";
    case msg::ComponentState::stopped:
      return "stopped";
    case msg::ComponentState::failed:
      return "failed";
  }
  return "?";
}

StatusReporter::StatusReporter(transport::Participant& p, std::string id, msg::ComponentKind kind,
                               Clock& clock, bool print)
    : id_(std::move(id)),
      kind_(kind),
      clock_(clock),
      print_(print),
      status_(p.create_writer<msg::ComponentStatus>(transport::topics::component_status)),
      heartbeat_(p.create_writer<msg::Heartbeat>(transport::topics::heartbeat)) {}

StatusReporter::~StatusReporter() {
  (void)status_.wait_for_acknowledgments(linger_);
}

void StatusReporter::set(msg::ComponentState state, double virtual_time, const std::string& text) {
  state_ = state;
  virtual_time_ = virtual_time;
  if (print_) {
    std::printf("@status %s %.6f %s\n", to_string(state), virtual_time, text.c_str());
    std::fflush(stdout);
  }
  msg::ComponentStatus s;
  s.component_id = id_.substr(0, msg::kMaxName);
  s.kind = kind_;
  s.state = state;
  s.virtual_time = virtual_time;
  s.wall_ns = clock_.now();
  s.message = text.substr(0, msg::kMaxText);
  // The stdout line above is what the launcher relies on; the topic is for
  // observers, so a failed write is reported, not fatal.
  if (auto st = status_.write(s); !st)
    std::fprintf(stderr, "%s: status not published: %s\n", id_.c_str(), st.message().c_str());
}

void StatusReporter::progress(double virtual_time) {
  virtual_time_ = virtual_time;
  const std::int64_t now = clock_.coarse_now();
  if (now - last_print_ < 100'000'000) return;
  last_print_ = now;
  if (print_) {
    std::printf("@status %s %.6f \n", to_string(state_), virtual_time);  // as with an empty text
    std::fflush(stdout);
  }
}

void StatusReporter::progress(double virtual_time, const std::string& text) {
  virtual_time_ = virtual_time;
  const std::int64_t now = clock_.coarse_now();
  if (now - last_print_ < 100'000'000) return;
  last_print_ = now;
  if (print_) {
    std::printf("@status %s %.6f %s\n", to_string(state_), virtual_time, text.c_str());
    std::fflush(stdout);
  }
}

void StatusReporter::beat() {
  const std::int64_t now = clock_.now();
  if (beats_ > 0 && now - last_beat_ < 200'000'000) return;
  last_beat_ = now;
  msg::Heartbeat hb;
  hb.component_id = id_.substr(0, msg::kMaxName);
  hb.kind = kind_;
  hb.count = ++beats_;
  hb.virtual_time = virtual_time_;
  hb.wall_ns = now;
  // Best effort by design (QoS heartbeat): a lost beat is what liveliness measures.
  if (auto st = heartbeat_.write(hb); !st && beats_ == 1)
    std::fprintf(stderr, "%s: heartbeat not published: %s\n", id_.c_str(), st.message().c_str());
}

}  // namespace fbsched::node
