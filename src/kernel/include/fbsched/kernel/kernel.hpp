// SPDX-License-Identifier: Apache-2.0
#pragma once
// The virtual CPU: an event-driven, preemptive kernel in virtual time with
// TrueTime's semantics (see docs/architecture.md, "Virtual CPU"):
//  - a periodic task is driven by a timer; an invocation that arrives while the
//    previous job is unfinished is queued FIFO, keeps its arrival time and has
//    deadline = arrival + period (the period in force at its arrival);
//  - set_period() changes only the timer period: the arrival already scheduled
//    stays, later ones use the new period (TrueTime 2.0; SetPeriod::retime
//    gives TrueTime 1.5's re-timing instead);
//  - at equal times a finishing job completes before new arrivals are taken.
// Time is integer nanoseconds so that simultaneous releases tie exactly.

#include <cstdint>
#include <deque>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace fbsched::kernel {

using Time = std::int64_t;  ///< nanoseconds
inline constexpr Time kNever = std::numeric_limits<Time>::max();

/// Seconds to kernel time, rounded to the nearest nanosecond.
[[nodiscard]] Time from_seconds(double s) noexcept;
[[nodiscard]] inline double to_seconds(Time t) noexcept {
  return static_cast<double>(t) * 1e-9;
}

enum class Scheduling { fixed_priority, edf };

/// What set_period() does to the arrival already scheduled.
///  - keep_release (TrueTime 2.0, the default): it stays; later arrivals use the new period.
///  - retime (TrueTime 1.5): it moves to max(now, last arrival + new period); before the
///    task's first arrival the offset is kept.
enum class SetPeriod { keep_release, retime };

struct TaskParams {
  std::string name;
  /// Smaller is more urgent (fixed priority; EDF tie-break).
  int priority = 0;
  /// Timer period, > 0.
  Time period = 0;
  /// First arrival.
  Time offset = 0;
};

enum class EventKind : std::uint8_t {
  arrival,
  release,
  start,
  preempt,
  resume,
  finish,
  deadline_miss
};
[[nodiscard]] const char* to_string(EventKind k) noexcept;

struct JobEvent {
  Time t;
  std::uint32_t task;
  std::uint64_t job;
  EventKind kind;
  friend bool operator==(const JobEvent&, const JobEvent&) = default;
};

struct Job {
  std::uint64_t index = 0;  ///< per task, from 0
  Time arrival = 0;
  Time deadline = 0;
  Time exec = 0;       ///< total execution demand
  Time remaining = 0;  ///< demand left
  Time start = -1;     ///< first dispatch, -1 until then
};

struct TaskStats {
  std::uint64_t arrivals = 0;
  std::uint64_t completed = 0;
  std::uint64_t deadline_misses = 0;
  Time busy = 0;  ///< CPU time consumed
};

/// The kernel's callbacks into whatever hosts the tasks (the executor).
class Hooks {
 public:
  virtual ~Hooks() = default;
  /// A job of `task` arrives at t; returns its execution demand (>= 0).
  virtual Time on_arrival(std::size_t task, std::uint64_t job, Time t) = 0;
  /// The job gets the CPU for the first time (a control job samples here).
  virtual void on_start(std::size_t task, const Job& job, Time t) = 0;
  /// The job completes (a control job actuates here). May call set_period().
  virtual void on_finish(std::size_t task, const Job& job, Time t) = 0;
};

class Kernel {
 public:
  /// Throws std::invalid_argument for a non-positive period or no tasks.
  Kernel(std::vector<TaskParams> tasks, Scheduling scheduling, Hooks& hooks,
         SetPeriod set_period_rule = SetPeriod::keep_release);

  /// Processes every event at times < t_end and leaves the clock at t_end
  /// (events at exactly t_end are taken by the next call).
  void run_until(Time t_end);
  /// New timer period for a task; the arrival already scheduled is kept or
  /// re-timed, as the kernel's SetPeriod rule says.
  void set_period(std::size_t task, Time period);
  /// Counts unfinished jobs whose deadline has passed as misses (once, at the end).
  void finalize();

  [[nodiscard]] Time now() const noexcept { return now_; }
  /// Total CPU busy time up to now.
  [[nodiscard]] Time busy() const noexcept { return busy_; }
  [[nodiscard]] Time period(std::size_t task) const { return tasks_.at(task).params.period; }
  [[nodiscard]] std::size_t size() const noexcept { return tasks_.size(); }
  [[nodiscard]] const TaskParams& params(std::size_t task) const { return tasks_.at(task).params; }
  [[nodiscard]] const TaskStats& stats(std::size_t task) const { return tasks_.at(task).stats; }
  /// Jobs arrived but not finished (queued or active) for a task.
  [[nodiscard]] std::size_t pending(std::size_t task) const { return tasks_.at(task).jobs.size(); }

  /// The job log; off by default to spare memory in long runs.
  void set_logging(bool on) { logging_ = on; }
  [[nodiscard]] const std::vector<JobEvent>& log() const noexcept { return log_; }
  /// The job log so far, which the kernel then forgets: a long run streams its
  /// log instead of holding it (log() then holds what came after).
  [[nodiscard]] std::vector<JobEvent> take_log() noexcept { return std::exchange(log_, {}); }

 private:
  struct Task {
    TaskParams params;
    std::deque<Job> jobs;  // front is the active job, the rest are queued
    Time next_arrival = 0;
    TaskStats stats;
  };
  static constexpr std::size_t kIdle = std::numeric_limits<std::size_t>::max();

  void record(Time t, std::size_t task, std::uint64_t job, EventKind kind);
  void arrive(std::size_t i);
  void finish(std::size_t i);
  void dispatch();
  [[nodiscard]] bool before(std::size_t a, std::size_t b) const noexcept;

  std::vector<Task> tasks_;
  Scheduling scheduling_;
  SetPeriod set_period_rule_;
  Hooks& hooks_;
  Time now_ = 0;
  Time busy_ = 0;
  std::size_t running_ = kIdle;
  bool logging_ = false;
  bool finalized_ = false;
  std::vector<JobEvent> log_;
};

}  // namespace fbsched::kernel
