// SPDX-License-Identifier: Apache-2.0
#pragma once
// The runtime's only view of time, so that tests can replace it. Times are
// nanoseconds on a monotonic clock (comparable across processes on one host
// for SteadyClock).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace fbsched::node {

/// Wakes a waiting runtime when data arrives. notify() may be called from
/// any thread (a middleware listener); it never blocks for long.
class Waker {
 public:
  /// Lock-free unless a thread is waiting (a composed run never waits on data).
  void notify() noexcept;
  /// A counter that notify() increments: wait until it differs from `seen`.
  [[nodiscard]] std::uint64_t generation() const noexcept {
    return generation_.load(std::memory_order_acquire);
  }
  /// Blocks until generation() != seen or `until_ns` on CLOCK_MONOTONIC.
  void wait(std::uint64_t seen, std::int64_t until_ns);
  /// Polls, without sleeping, until generation() != seen (true) or `ns` of
  /// CLOCK_MONOTONIC passed (false). Bounded busy waiting: for request/reply
  /// answers expected within microseconds.
  [[nodiscard]] bool spin(std::uint64_t seen, std::int64_t ns) const noexcept;

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> waiters_{0};
};

class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual std::int64_t now() const noexcept = 0;
  /// now() to within a few milliseconds, cheaper: for stamps and rate limits
  /// on the hot path (clock_gettime is not free on every machine).
  [[nodiscard]] virtual std::int64_t coarse_now() const noexcept { return now(); }
  /// Sleeps until `t` (absolute).
  virtual void sleep_until(std::int64_t t) = 0;
  /// Sleeps until `t` or until `waker` moves past generation `seen`.
  virtual void wait_until(std::int64_t t, Waker& waker, std::uint64_t seen) = 0;
};

/// CLOCK_MONOTONIC; sleeps with clock_nanosleep(TIMER_ABSTIME).
class SteadyClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now() const noexcept override;
  /// CLOCK_MONOTONIC_COARSE: the last tick, no hardware clock read.
  [[nodiscard]] std::int64_t coarse_now() const noexcept override;
  void sleep_until(std::int64_t t) override;
  void wait_until(std::int64_t t, Waker& waker, std::uint64_t seen) override;
  /// The process-wide instance.
  static SteadyClock& instance();
};

/// Time moves only when someone waits: a wait with nothing to wake it jumps
/// straight to its deadline. A 15-s peer timeout then costs no wall time.
class FakeClock final : public Clock {
 public:
  explicit FakeClock(std::int64_t start = 1'000'000'000) : now_(start) {}
  [[nodiscard]] std::int64_t now() const noexcept override {
    return now_.load(std::memory_order_acquire);
  }
  void sleep_until(std::int64_t t) override {
    // Atomic: a node's helper thread (the command desk) may read the time too.
    std::int64_t cur = now_.load(std::memory_order_acquire);
    while (t > cur && !now_.compare_exchange_weak(cur, t, std::memory_order_acq_rel)) {
    }
  }
  void wait_until(std::int64_t t, Waker& waker, std::uint64_t seen) override {
    if (waker.generation() == seen) sleep_until(t);
  }
  void advance(std::int64_t dt) { now_.fetch_add(dt, std::memory_order_acq_rel); }

 private:
  std::atomic<std::int64_t> now_;
};

}  // namespace fbsched::node
