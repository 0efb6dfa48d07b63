// SPDX-License-Identifier: Apache-2.0
#include "fbsched/kernel/kernel.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <vector>

using namespace fbsched::kernel;
using K = EventKind;

namespace {

// Execution demands per task and job; records what the kernel calls back.
struct Script final : Hooks {
  std::vector<std::vector<Time>> exec;
  std::vector<Job> finished;
  std::function<void(std::size_t, const Job&, Time)> finish_hook;
  Time on_arrival(std::size_t task, std::uint64_t job, Time) override {
    const auto& e = exec.at(task);
    return job < e.size() ? e[job] : e.back();
  }
  void on_start(std::size_t, const Job&, Time) override {}
  void on_finish(std::size_t task, const Job& job, Time t) override {
    finished.push_back(job);
    if (finish_hook) finish_hook(task, job, t);
  }
};

}  // namespace

TEST(Kernel, HigherPriorityArrivalPreemptsAndLowerResumes) {
  Script s;
  s.exec = {{2}, {5}};
  Kernel k({{"H", 0, 10, 3}, {"L", 1, 20, 0}}, Scheduling::fixed_priority, s);
  k.set_logging(true);
  k.run_until(10);
  const std::vector<JobEvent> expected{
      {0, 1, 0, K::arrival}, {0, 1, 0, K::release}, {0, 1, 0, K::start}, {3, 0, 0, K::arrival},
      {3, 0, 0, K::release}, {3, 1, 0, K::preempt}, {3, 0, 0, K::start}, {5, 0, 0, K::finish},
      {5, 1, 0, K::resume},  {7, 1, 0, K::finish}};
  EXPECT_EQ(k.log(), expected);
  EXPECT_EQ(k.busy(), 7);
  EXPECT_EQ(k.now(), 10);
}

TEST(Kernel, OverrunQueuesNextInvocationKeepingItsArrivalAndDeadline) {
  Script s;
  s.exec = {{6, 1, 1}};
  Kernel k({{"A", 0, 4, 0}}, Scheduling::fixed_priority, s);
  k.set_logging(true);
  k.run_until(9);
  const std::vector<JobEvent> expected{
      {0, 0, 0, K::arrival}, {0, 0, 0, K::release}, {0, 0, 0, K::start},
      {4, 0, 1, K::arrival}, {6, 0, 0, K::finish},  {6, 0, 0, K::deadline_miss},
      {6, 0, 1, K::release}, {6, 0, 1, K::start},   {7, 0, 1, K::finish},
      {8, 0, 2, K::arrival}, {8, 0, 2, K::release}, {8, 0, 2, K::start}};
  EXPECT_EQ(k.log(), expected);
  ASSERT_EQ(s.finished.size(), 2u);
  EXPECT_EQ(s.finished[1].arrival, 4);
  EXPECT_EQ(s.finished[1].deadline, 8);
  EXPECT_EQ(s.finished[1].start, 6);
  EXPECT_EQ(k.stats(0).deadline_misses, 1u);
}

TEST(Kernel, PeriodChangeKeepsTheReleaseAlreadyScheduled) {
  Script s;
  s.exec = {{1}};
  Kernel k({{"A", 0, 10, 0}}, Scheduling::fixed_priority, s);
  s.finish_hook = [&](std::size_t, const Job& j, Time) {
    if (j.index == 0) k.set_period(0, 3);
  };
  k.set_logging(true);
  k.run_until(17);
  std::vector<Time> arrivals;
  for (const auto& e : k.log())
    if (e.kind == K::arrival) arrivals.push_back(e.t);
  EXPECT_EQ(arrivals, (std::vector<Time>{0, 10, 13, 16}));
  ASSERT_GE(s.finished.size(), 2u);
  EXPECT_EQ(s.finished[1].deadline, 13);  // arrival 10 + new period 3
}

TEST(Kernel, DeadlineMissesAreCountedAtFinishAndForOverdueJobsAtTheEnd) {
  Script s;
  s.exec = {{3}, {3}};
  Kernel k({{"H", 0, 5, 0}, {"L", 1, 5, 0}}, Scheduling::fixed_priority, s);
  k.set_logging(true);
  k.run_until(20);
  // L0 finishes at 9 (deadline 5), L1 at 15 (deadline 10); L2 (deadline 15) is
  // still running at 20 and L3 (deadline 20) is queued.
  EXPECT_EQ(k.stats(1).deadline_misses, 2u);
  k.finalize();
  EXPECT_EQ(k.stats(1).deadline_misses, 3u);
  EXPECT_EQ(k.stats(1).arrivals, 4u);
  EXPECT_EQ(k.stats(1).completed, 2u);
  EXPECT_EQ(k.stats(0).deadline_misses, 0u);
  std::vector<Time> misses;
  for (const auto& e : k.log())
    if (e.kind == K::deadline_miss) misses.push_back(e.t);
  EXPECT_EQ(misses, (std::vector<Time>{9, 15, 20}));
  k.finalize();  // idempotent
  EXPECT_EQ(k.stats(1).deadline_misses, 3u);
}

TEST(Kernel, EdfRunsEarliestDeadlineFirstRegardlessOfPriority) {
  Script s;
  s.exec = {{4}, {1}};
  Kernel k({{"A", 0, 10, 0}, {"B", 1, 4, 0}}, Scheduling::edf, s);
  k.set_logging(true);
  k.run_until(7);
  const std::vector<JobEvent> expected{
      {0, 0, 0, K::arrival}, {0, 0, 0, K::release}, {0, 1, 0, K::arrival}, {0, 1, 0, K::release},
      {0, 1, 0, K::start},   {1, 1, 0, K::finish},  {1, 0, 0, K::start},   {4, 1, 1, K::arrival},
      {4, 1, 1, K::release}, {4, 0, 0, K::preempt}, {4, 1, 1, K::start},   {5, 1, 1, K::finish},
      {5, 0, 0, K::resume},  {6, 0, 0, K::finish}};
  EXPECT_EQ(k.log(), expected);
}

TEST(Kernel, FixedPriorityIgnoresDeadlines) {
  Script s;
  s.exec = {{4}, {1}};
  Kernel k({{"A", 0, 10, 0}, {"B", 1, 4, 0}}, Scheduling::fixed_priority, s);
  k.set_logging(true);
  k.run_until(7);
  std::vector<std::pair<Time, std::uint32_t>> starts;
  for (const auto& e : k.log())
    if (e.kind == K::start) starts.emplace_back(e.t, e.task);
  EXPECT_EQ(starts, (std::vector<std::pair<Time, std::uint32_t>>{{0, 0}, {4, 1}, {5, 1}}));
}

TEST(Kernel, ZeroLengthJobsCompleteAtTheirArrival) {
  Script s;
  s.exec = {{0}};
  Kernel k({{"A", 0, 5, 0}}, Scheduling::fixed_priority, s);
  k.run_until(12);
  EXPECT_EQ(k.stats(0).completed, 3u);
  EXPECT_EQ(k.busy(), 0);
}

TEST(Kernel, RejectsNonPositivePeriods) {
  Script s;
  s.exec = {{1}};
  EXPECT_THROW(Kernel({{"A", 0, 0, 0}}, Scheduling::fixed_priority, s), std::invalid_argument);
  Kernel k({{"A", 0, 5, 0}}, Scheduling::fixed_priority, s);
  EXPECT_THROW(k.set_period(0, -1), std::invalid_argument);
}
