// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sim/acceptance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fbsched::sim {

const char* to_string(Outcome o) noexcept {
  switch (o) {
    case Outcome::applied:
      return "applied";
    case Outcome::no_answer:
      return "no_answer";
    case Outcome::rejected:
      return "rejected";
    case Outcome::held:
      return "held";
  }
  return "?";
}

CommandAcceptance::CommandAcceptance(std::vector<double> h_max, AcceptanceSettings settings)
    : h_max_(std::move(h_max)), settings_(settings) {}

std::optional<std::string> CommandAcceptance::offer(const Command& c, std::uint64_t report_seq) {
  const auto refuse = [&](std::string why) {
    ++rejected_;
    return std::optional<std::string>(std::move(why));
  };
  if (!bound(c.sender)) {
    std::string list;
    for (const auto& b : settings_.bound) list += (list.empty() ? "" : ", ") + b;
    return refuse("its sender '" + c.sender + "' is not a scheduler this executor is bound to (" +
                  list + ")");
  }
  if (c.periods.size() != h_max_.size())
    return refuse("command has " + std::to_string(c.periods.size()) + " periods, expected " +
                  std::to_string(h_max_.size()));
  for (std::size_t k = 0; k < c.periods.size(); ++k) {
    const double h = c.periods[k];
    if (!std::isfinite(h)) return refuse("period " + std::to_string(k) + " is not finite");
    // 1 ns is the kernel's resolution: anything shorter cannot be scheduled.
    if (!(h >= 1e-9)) return refuse("period " + std::to_string(k) + " is not positive");
    if (k < settings_.h_min.size() && h < settings_.h_min[k] * (1.0 - 1e-12)) {
      char b[96];
      std::snprintf(b, sizeof b, " (%.6g s) is below h_min (%.6g s)", h, settings_.h_min[k]);
      return refuse("period " + std::to_string(k) + b);
    }
    if (h > h_max_[k] * (1.0 + 1e-12))
      return refuse("period " + std::to_string(k) + " exceeds h_max");
  }
  // The values first: a malformed command is named for what is wrong with it,
  // whichever report it arrives during.
  if (settings_.realtime) {
    // The newest answer to any report up to this one, newer than the last applied.
    if (c.seq > report_seq || c.seq + 1 <= last_applied_)
      return refuse("sequence number " + std::to_string(c.seq) +
                    " is not newer than the last command applied");
  } else if (c.seq != report_seq) {
    return refuse("sequence number " + std::to_string(c.seq) + " does not match report " +
                  std::to_string(report_seq));
  }
  return std::nullopt;
}

bool CommandAcceptance::bound(const std::string& sender) const {
  return settings_.bound.empty() ||
         std::find(settings_.bound.begin(), settings_.bound.end(), sender) != settings_.bound.end();
}

Outcome CommandAcceptance::resolve(const Answer& a) {
  Outcome v = a.command ? Outcome::applied : a.rejected ? Outcome::rejected : Outcome::no_answer;
  if (settings_.realtime) {
    // Nothing new is normal in real time: hold, unless the silence is long.
    if (v == Outcome::applied) {
      without_command_ = 0;
      last_applied_ = a.command->seq + 1;
    } else if (++without_command_ < settings_.fallback_after) {
      v = Outcome::held;
    }
  }
  return v;
}

}  // namespace fbsched::sim
