// SPDX-License-Identifier: Apache-2.0
#include "fbsched/node/clock.hpp"

#include <cerrno>
#include <chrono>
#include <ctime>

namespace fbsched::node {

void Waker::notify() noexcept {
  generation_.fetch_add(1, std::memory_order_acq_rel);
  if (waiters_.load(std::memory_order_acquire) == 0) return;
  { const std::lock_guard lock(mutex_); }  // a waiter between its check and its wait sees it
  cv_.notify_all();
}

void Waker::wait(std::uint64_t seen, std::int64_t until_ns) {
  std::unique_lock lock(mutex_);
  waiters_.fetch_add(1, std::memory_order_acq_rel);
  while (generation_.load(std::memory_order_acquire) == seen) {
    const std::int64_t left = until_ns - SteadyClock::instance().now();
    if (left <= 0) break;
    cv_.wait_for(lock, std::chrono::nanoseconds(left));
  }
  waiters_.fetch_sub(1, std::memory_order_acq_rel);
}

bool Waker::spin(std::uint64_t seen, std::int64_t ns) const noexcept {
  const SteadyClock& clock = SteadyClock::instance();
  const std::int64_t until = clock.now() + ns;
  for (std::uint32_t i = 0;; ++i) {
    if (generation_.load(std::memory_order_acquire) != seen) return true;
    // The clock every 16 rounds: reading it costs more than a round.
    if ((i & 15) == 15 && clock.now() >= until) return false;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

std::int64_t SteadyClock::now() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t SteadyClock::coarse_now() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC_COARSE, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void SteadyClock::sleep_until(std::int64_t t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void SteadyClock::wait_until(std::int64_t t, Waker& waker, std::uint64_t seen) {
  waker.wait(seen, t);
}

SteadyClock& SteadyClock::instance() {
  static SteadyClock clock;
  return clock;
}

}  // namespace fbsched::node
