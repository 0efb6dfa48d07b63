// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sim/predictor.hpp"

#include <algorithm>

namespace fbsched::sim {

StatePredictor::StatePredictor(const std::vector<config::LoopSpec>& loops) {
  loops_.reserve(loops.size());
  for (const auto& l : loops) {
    Loop s{core::LtiPlant(l.plant),
           false,
           0.0,
           Eigen::VectorXd::Zero(l.plant.states()),
           0,
           0.0,
           false,
           std::vector<Sent>(kHistory),
           0,
           0};
    loops_.push_back(std::move(s));
  }
}

void StatePredictor::on_state(std::size_t loop, double t, const double* x, std::size_t n, double y,
                              std::uint64_t applied_seq) {
  Loop& l = loops_.at(loop);
  l.have = true;
  l.t = t;
  l.applied = applied_seq;
  l.y = y;
  l.state_ok = static_cast<Eigen::Index>(n) == l.x.size();
  if (l.state_ok)
    for (std::size_t i = 0; i < n; ++i) l.x(static_cast<Eigen::Index>(i)) = x[i];
}

void StatePredictor::on_actuation(std::size_t loop, std::uint64_t seq, double t, double u) {
  Loop& l = loops_.at(loop);
  l.ring[l.head] = Sent{seq, t, u};
  l.head = (l.head + 1) % kHistory;
  l.size = std::min(l.size + 1, kHistory);
}

std::optional<double> StatePredictor::state_time(std::size_t loop) const {
  const Loop& l = loops_.at(loop);
  return l.have ? std::optional(l.t) : std::nullopt;
}

std::optional<double> StatePredictor::predict(std::size_t loop, double t) {
  Loop& l = loops_.at(loop);
  if (!l.have) return std::nullopt;
  if (!l.state_ok) return l.y;
  // The oldest remembered entry first; the input at the sample's time is the
  // applied actuation's (0 before any), or, if it is forgotten, the oldest known.
  const std::size_t first = (l.head + kHistory - l.size) % kHistory;
  double u = 0.0;
  std::size_t k = 0;  // entries [k, size) are after the applied one
  if (l.applied != 0) {
    u = l.size > 0 ? l.ring[first].u : 0.0;
    for (; k < l.size; ++k) {
      const Sent& s = l.ring[(first + k) % kHistory];
      if (s.seq > l.applied) break;
      u = s.u;
    }
  }
  l.model.set_state(l.x);
  l.model.set_input(u);
  double at = l.t;
  for (; k < l.size && at < t; ++k) {
    const Sent& s = l.ring[(first + k) % kHistory];
    // Not applied by the sample's time: the plant applies it at its own time or later.
    const double from = std::max(s.t, at);
    if (from >= t) break;
    l.model.advance(from - at);
    l.model.set_input(s.u);
    at = from;
  }
  l.model.advance(t - at);  // no-op if the sample is newer than t
  return l.model.output0();
}

}  // namespace fbsched::sim
