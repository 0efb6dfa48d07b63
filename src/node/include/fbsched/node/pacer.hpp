// SPDX-License-Identifier: Apache-2.0
#pragma once
// How virtual time meets wall time. A pacer tells a node, at each step, how
// far virtual time may go and when to step next; the node never sleeps
// itself. Virtual and clock times are integer nanoseconds, so the windows a
// lockstep run steps through are exact.

#include <cstdint>

namespace fbsched::node {

class Pacer {
 public:
  virtual ~Pacer() = default;
  /// The run starts at clock time `now`.
  virtual void start(std::int64_t now) = 0;
  struct Target {
    /// Step now (true), or not yet.
    bool due = true;
    /// When the next step is due (clock ns); 0: at once.
    std::int64_t wake_at = 0;
    /// How far virtual time may advance (since the run's start) [ns].
    std::int64_t virtual_ns = 0;
  };
  [[nodiscard]] virtual Target next(std::int64_t now) = 0;
};

/// As fast as the peers allow: one `quantum` of virtual time per step.
class LockstepPacer final : public Pacer {
 public:
  explicit LockstepPacer(std::int64_t quantum_ns) : quantum_(quantum_ns) {}
  void start(std::int64_t) override { k_ = 0; }
  Target next(std::int64_t) override { return {true, 0, ++k_ * quantum_}; }

 private:
  std::int64_t quantum_;
  std::int64_t k_ = 0;
};

/// Wall-clock pacing at `speed` virtual seconds per wall second (1 = real
/// time, > 1 accelerated), in wall steps of `step_ns`: step k is due at
/// start + k * step_ns and may advance virtual time to k * step_ns * speed.
/// A lockstep run paced this way still waits for its peers at every step.
class WallPacer final : public Pacer {
 public:
  WallPacer(double speed, std::int64_t step_ns) : speed_(speed), step_ns_(step_ns) {}
  void start(std::int64_t now) override {
    start_ = now;
    k_ = 0;
  }
  Target next(std::int64_t now) override {
    const std::int64_t due = start_ + (k_ + 1) * step_ns_;
    if (now < due) return {false, due, virtual_at(k_)};
    ++k_;
    return {true, due + step_ns_, virtual_at(k_)};
  }
  [[nodiscard]] double speed() const noexcept { return speed_; }
  /// Wall time of the last step due, since the start [s].
  [[nodiscard]] double elapsed_s() const noexcept {
    return static_cast<double>(k_ * step_ns_) * 1e-9;
  }

 private:
  [[nodiscard]] std::int64_t virtual_at(std::int64_t k) const noexcept {
    return static_cast<std::int64_t>(static_cast<double>(k * step_ns_) * speed_);
  }
  double speed_;
  std::int64_t step_ns_;
  std::int64_t start_ = 0;
  std::int64_t k_ = 0;
};

}  // namespace fbsched::node
