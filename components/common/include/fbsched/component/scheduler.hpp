#pragma once
// The feedback scheduler as an independent DDS component: hosts any policy
// and steers every executor that reports to it, one policy instance per
// executor id (keyed instances), so executors never disturb one another.

#include "fbsched/component/runtime.hpp"

namespace fbsched::component {

struct SchedulerOptions {
  RunOptions run;
  /// Stop after answering this many reports in total (0: run until stopped).
  std::uint64_t max_decisions = 0;
};

int run_scheduler(const SchedulerOptions& opt, transport::Participant& participant,
                  const std::string& id);

}  // namespace fbsched::component
