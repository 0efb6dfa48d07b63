#pragma once
// The logger as a DDS component: subscribes to a lockstep run's traces and
// writes the same files as `fbsched simulate` (CSV traces, summary.json),
// through the same sim::collect(). It also records every component's status
// changes and liveliness (events.csv), e.g. a lost scheduler.

#include <filesystem>

#include "fbsched/component/runtime.hpp"

namespace fbsched::component {

struct LoggerOptions {
  RunOptions run;
  std::filesystem::path out = "results/logger";
  std::uint32_t executor_id = 1;
  /// After the run's end, wait this long (wall) for samples still in flight.
  double drain_timeout = 10.0;
  /// Give up if no run starts within this many wall seconds.
  double start_timeout = 60.0;
};

int run_logger(const LoggerOptions& opt, transport::Participant& participant,
               const std::string& id);

}  // namespace fbsched::component
