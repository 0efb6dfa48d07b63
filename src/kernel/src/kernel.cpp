// SPDX-License-Identifier: Apache-2.0
#include "fbsched/kernel/kernel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fbsched::kernel {

Time from_seconds(double s) noexcept {
  return static_cast<Time>(std::llround(s * 1e9));
}

const char* to_string(EventKind k) noexcept {
  switch (k) {
    case EventKind::arrival:
      return "arrival";
    case EventKind::release:
      return "release";
    case EventKind::start:
      return "start";
    case EventKind::preempt:
      return "preempt";
    case EventKind::resume:
      return "resume";
    case EventKind::finish:
      return "finish";
    case EventKind::deadline_miss:
      return "deadline_miss";
  }
  return "?";
}

Kernel::Kernel(std::vector<TaskParams> tasks, Scheduling scheduling, Hooks& hooks,
               SetPeriod set_period_rule)
    : scheduling_(scheduling), set_period_rule_(set_period_rule), hooks_(hooks) {
  if (tasks.empty()) throw std::invalid_argument("kernel: no tasks");
  for (auto& p : tasks) {
    if (p.period <= 0)
      throw std::invalid_argument("kernel: task '" + p.name + "' period must be > 0");
    if (p.offset < 0)
      throw std::invalid_argument("kernel: task '" + p.name + "' offset must be >= 0");
    Task t;
    t.next_arrival = p.offset;
    t.params = std::move(p);
    tasks_.push_back(std::move(t));
  }
}

void Kernel::record(Time t, std::size_t task, std::uint64_t job, EventKind kind) {
  if (logging_) log_.push_back({t, static_cast<std::uint32_t>(task), job, kind});
}

void Kernel::set_period(std::size_t task, Time period) {
  if (period <= 0) throw std::invalid_argument("kernel: period must be > 0");
  Task& t = tasks_.at(task);
  if (set_period_rule_ == SetPeriod::retime && t.stats.arrivals > 0) {
    // TrueTime 1.5: the next arrival is re-timed from the last one.
    const Time last = t.next_arrival - t.params.period;
    t.next_arrival = std::max(now_, last + period);
  }
  t.params.period = period;
}

bool Kernel::before(std::size_t a, std::size_t b) const noexcept {
  const Task& ta = tasks_[a];
  const Task& tb = tasks_[b];
  if (scheduling_ == Scheduling::edf) {
    const Time da = ta.jobs.front().deadline, db = tb.jobs.front().deadline;
    if (da != db) return da < db;
  }
  if (ta.params.priority != tb.params.priority) return ta.params.priority < tb.params.priority;
  return a < b;
}

void Kernel::arrive(std::size_t i) {
  Task& t = tasks_[i];
  const std::uint64_t index = t.stats.arrivals++;
  const Time exec = hooks_.on_arrival(i, index, now_);
  Job job;
  job.index = index;
  job.arrival = now_;
  job.deadline = now_ + t.params.period;
  job.exec = exec < 0 ? 0 : exec;
  job.remaining = job.exec;
  t.jobs.push_back(job);
  record(now_, i, index, EventKind::arrival);
  if (t.jobs.size() == 1) record(now_, i, index, EventKind::release);
  t.next_arrival += t.params.period;
}

void Kernel::finish(std::size_t i) {
  Task& t = tasks_[i];
  const Job job = t.jobs.front();
  t.jobs.pop_front();
  running_ = kIdle;
  ++t.stats.completed;
  record(now_, i, job.index, EventKind::finish);
  if (now_ > job.deadline) {
    ++t.stats.deadline_misses;
    record(now_, i, job.index, EventKind::deadline_miss);
  }
  hooks_.on_finish(i, job, now_);
  if (!t.jobs.empty()) record(now_, i, t.jobs.front().index, EventKind::release);
}

void Kernel::dispatch() {
  std::size_t best = kIdle;
  for (std::size_t i = 0; i < tasks_.size(); ++i)
    if (!tasks_[i].jobs.empty() && (best == kIdle || before(i, best))) best = i;
  if (best == running_) return;
  if (running_ != kIdle)
    record(now_, running_, tasks_[running_].jobs.front().index, EventKind::preempt);
  running_ = best;
  if (best == kIdle) return;
  Job& job = tasks_[best].jobs.front();
  if (job.start < 0) {
    job.start = now_;
    record(now_, best, job.index, EventKind::start);
    hooks_.on_start(best, job, now_);
  } else {
    record(now_, best, job.index, EventKind::resume);
  }
}

void Kernel::run_until(Time t_end) {
  while (true) {
    Time next = kNever;
    for (const Task& t : tasks_)
      if (t.next_arrival < next) next = t.next_arrival;
    if (running_ != kIdle) next = std::min(next, now_ + tasks_[running_].jobs.front().remaining);
    const Time until = std::max(now_, std::min(next, t_end));
    if (running_ != kIdle) {
      const Time dt = until - now_;
      tasks_[running_].jobs.front().remaining -= dt;
      tasks_[running_].stats.busy += dt;
      busy_ += dt;
    }
    now_ = until;
    if (next >= t_end) break;
    if (running_ != kIdle && tasks_[running_].jobs.front().remaining == 0) finish(running_);
    for (std::size_t i = 0; i < tasks_.size(); ++i)
      if (tasks_[i].next_arrival == now_) arrive(i);
    dispatch();
  }
}

void Kernel::finalize() {
  if (finalized_) return;
  finalized_ = true;
  for (std::size_t i = 0; i < tasks_.size(); ++i)
    for (const Job& j : tasks_[i].jobs)
      if (j.deadline < now_) {
        ++tasks_[i].stats.deadline_misses;
        record(now_, i, j.index, EventKind::deadline_miss);
      }
}

}  // namespace fbsched::kernel
