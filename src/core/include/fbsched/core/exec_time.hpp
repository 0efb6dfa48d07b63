// SPDX-License-Identifier: Apache-2.0
#pragma once
// Execution-time model: piecewise-constant averages (the paper's Table 3) or
// piecewise-linear ones (a ramp), scaled per job by (1 + eps),
// eps ~ N(0, variance), from a seeded stream.

#include <cmath>
#include <vector>

#include "fbsched/core/rng.hpp"

namespace fbsched::core {

struct ExecSegment {
  /// Start of the segment [s]; the first segment starts at 0.
  double start = 0.0;
  /// Average execution time c-bar in this segment [s].
  double mean = 0.0;
};

struct ExecProfile {
  /// Segments sorted by start; segment k covers [start_k, start_{k+1}).
  std::vector<ExecSegment> segments;
  /// Variance of eps; the paper uses 0.01.
  double noise_variance = 0.01;
  /// false: c-bar holds each segment's mean until the next start (the paper).
  /// true: c-bar interpolates linearly between consecutive starts, and holds
  /// the last mean after the last start.
  bool linear = false;
  /// c-bar at time t.
  [[nodiscard]] double mean_at(double t) const noexcept;
};

/// Draws one job's execution time at a time. Deterministic per (seed, stream).
class ExecTimeModel {
 public:
  ExecTimeModel(ExecProfile profile, std::uint64_t seed, std::uint64_t stream)
      : profile_(std::move(profile)), rng_(seed, stream), sd_(std::sqrt(profile_.noise_variance)) {}
  /// c = max(0, (1 + eps) c-bar(t)) for a job arriving at t.
  double draw(double t) noexcept {
    const double mean = profile_.mean_at(t);
    if (sd_ == 0.0) return mean;
    const double c = (1.0 + sd_ * rng_.normal()) * mean;
    return c > 0.0 ? c : 0.0;
  }
  [[nodiscard]] const ExecProfile& profile() const noexcept { return profile_; }

 private:
  ExecProfile profile_;
  Rng rng_;
  double sd_;
};

}  // namespace fbsched::core
