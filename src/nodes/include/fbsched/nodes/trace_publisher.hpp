// SPDX-License-Identifier: Apache-2.0
#pragma once
// Publishes what the logger needs to rebuild an executor's run: one
// InvocationRecord per FS invocation and one JobStatistics per window as they
// happen, the job log in full batches as it grows (checked at each window),
// then its rest, the totals and the counts for the run's end.
// Over DDS the samples are written from their own threads, so a slow reader
// never holds up the executor; in process they are written at once.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/node/node.hpp"
#include "fbsched/sim/executor.hpp"

namespace fbsched::nodes {

/// A writer whose samples are written by a thread of its own (threaded), or
/// at once. flush() waits until every queued sample is written and returns
/// the first error, then waits for the acknowledgments; a stop ends both waits.
///
/// `window` (threaded only; 0: none): the writer keeps only its last samples
/// per instance (the profile's writer_depth, docs/topics.md), so after each
/// `window` samples the thread waits up to kPace for the readers to
/// acknowledge them: a reader that keeps up loses nothing in a burst (a logger
/// descheduled for up to about kPace on a loaded machine included), and a
/// stuck one costs at most kPace per window. The wait looks for a stop every
/// kPaceStep.
template <class T>
class AsyncWriter {
 public:
  static constexpr std::chrono::milliseconds kPace{500};
  static constexpr std::chrono::milliseconds kPaceStep{20};

  AsyncWriter(transport::Writer<T> w, bool threaded, std::int32_t window = 0)
      : writer_(std::move(w)), window_(window) {
    if (threaded) thread_ = std::thread([this] { loop(); });
  }
  ~AsyncWriter() {
    {
      const std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  AsyncWriter(const AsyncWriter&) = delete;
  AsyncWriter& operator=(const AsyncWriter&) = delete;

  void push(T sample) {
    if (!thread_.joinable()) {
      if (auto st = writer_.write(sample); !st && error_.ok()) error_ = st;
      return;
    }
    {
      const std::lock_guard lock(mutex_);
      if (!error_.ok() || done_) return;  // the rest would fail (or wait) the same way
      queue_.push_back(std::move(sample));
    }
    wake_.notify_all();
  }
  /// `stopped()` is polled every few ms: when it holds, flush() gives up
  /// (the queued samples are dropped) and returns a timeout "stopped".
  transport::Status flush(transport::Duration ack_timeout, const std::function<bool()>& stopped) {
    const auto slice = std::chrono::milliseconds(20);
    std::unique_lock lock(mutex_);
    while (!idle_.wait_for(lock, slice, [this] { return queue_.empty() && !busy_; }))
      if (stopped()) {
        done_ = true;  // the thread drops what is left
        stopping_.store(true, std::memory_order_relaxed);
        queue_.clear();
        return {transport::Errc::timeout, "stopped"};
      }
    if (!error_.ok()) return error_;
    lock.unlock();
    const auto deadline = std::chrono::steady_clock::now() + ack_timeout;
    while (true) {
      const auto left = deadline - std::chrono::steady_clock::now();
      auto st = writer_.wait_for_acknowledgments(std::max(
          transport::Duration(0),
          std::min<transport::Duration>(slice, std::chrono::ceil<transport::Duration>(left))));
      if (st || st.code() != transport::Errc::timeout || left <= slice) return st;
      if (stopped()) return {transport::Errc::timeout, "stopped"};
    }
  }
  [[nodiscard]] std::int32_t matched_count() const noexcept { return writer_.matched_count(); }
  /// Every queued sample is written and every matched reader acknowledged it (no wait).
  [[nodiscard]] bool acknowledged() {
    {
      const std::lock_guard lock(mutex_);
      if (!queue_.empty() || busy_) return false;
    }
    return writer_.wait_for_acknowledgments(transport::Duration::zero()).ok();
  }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    std::int32_t since_pace = 0;
    while (true) {
      wake_.wait(lock, [this] { return done_ || !queue_.empty(); });
      if (done_) return;  // the destructor or a stop: what is queued is dropped
      std::vector<T> batch;
      batch.swap(queue_);
      busy_ = true;
      lock.unlock();
      for (const auto& s : batch) {
        if (auto st = writer_.write(s); !st) {
          const std::lock_guard l(mutex_);
          if (error_.ok()) error_ = st;
          queue_.clear();
          break;  // the rest would block as long each
        }
        if (window_ > 0 && ++since_pace >= window_) {
          since_pace = 0;
          for (auto waited = std::chrono::milliseconds::zero();
               waited < kPace && !stopping_.load(std::memory_order_relaxed) &&
               !writer_.wait_for_acknowledgments(kPaceStep).ok();
               waited += kPaceStep) {
          }
        }
        if (stopping_.load(std::memory_order_relaxed)) break;
      }
      lock.lock();
      busy_ = false;
      idle_.notify_all();
    }
  }
  transport::Writer<T> writer_;
  std::int32_t window_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::vector<T> queue_;
  bool busy_ = false, done_ = false;
  std::atomic<bool> stopping_{false};
  transport::Status error_;
  std::thread thread_;
};

class TracePublisher {
 public:
  static constexpr std::chrono::milliseconds kAckWait{1000};

  TracePublisher(node::NodeContext& ctx, std::uint32_t executor_id);

  /// Hooks the executor's invocation and window callbacks; `on_invocation`
  /// (optional) is called too, e.g. for status.
  void attach(sim::Executor& ex, const config::Scenario& sc,
              std::function<void(const sim::Invocation&)> on_invocation = {});
  /// All trace writers matched at least one reader.
  [[nodiscard]] bool connected() const;
  /// The readers each trace writer matched, for missing-peer messages.
  [[nodiscard]] std::string describe() const;
  /// The fewest readers matched by any of its writers (--wait-for-observers).
  [[nodiscard]] std::int32_t fewest_readers() const;
  /// Writes the trace primers (wire::kPrimerSeq) once the writers matched the logger.
  void prime();
  /// Every matched reader acknowledged the primers: the run's traces may start.
  [[nodiscard]] bool primed();
  /// After ex.finish(): sends the rest of the job log and the totals, waits until every
  /// trace sample is out (and up to kAckWait for the acknowledgments), and fills the
  /// counts of `end`. Throws NodeError if a write failed; returns early on a stop.
  void finish(const sim::Executor& ex, const config::Scenario& sc, msg::TimeControl& end);

 private:
  // Sends the job log's entries from jobs_sent_ up to `upto` in batches numbered on.
  void send_jobs(const std::vector<kernel::JobEvent>& log, std::size_t upto);

  node::NodeContext& ctx_;
  std::uint32_t id_;
  std::size_t jobs_sent_ = 0;
  std::uint64_t batches_sent_ = 0;
  AsyncWriter<msg::InvocationRecord> invocations_;
  AsyncWriter<msg::JobStatistics> windows_;
  AsyncWriter<msg::JobEventBatch> jobs_;
};

}  // namespace fbsched::nodes
