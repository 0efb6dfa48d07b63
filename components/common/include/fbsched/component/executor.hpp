#pragma once
// The control-task executor as a DDS component: sim::Executor with its plant
// and scheduler ports over DDS, in lockstep (docs/deploy.md, "Time model").

#include <cstdint>
#include <optional>
#include <string>

#include "fbsched/component/runtime.hpp"
#include "fbsched/sim/executor.hpp"

namespace fbsched::component {

struct ExecutorOptions {
  RunOptions run;
  /// Key of this executor's instances on every topic.
  std::uint32_t executor_id = 1;
  /// Wall-clock wait for the scheduler's command per FS invocation [s].
  double scheduler_timeout = 1.0;
  /// Wall-clock wait for the plant's answer per sample [s]; the plant is required.
  double plant_timeout = 5.0;
  /// Wall-clock wait for the plant, scheduler and logger to appear at start [s].
  double peer_timeout = 15.0;
  /// Virtual seconds per wall second; 0 runs as fast as lockstep allows.
  double speed = 0.0;
  /// Wait for a logger at start and for it to finish at the end.
  bool require_logger = true;
};

/// Runs one executor to the end of the scenario. Returns the exit code.
int run_executor(const ExecutorOptions& opt, transport::Participant& participant,
                 const std::string& id);

}  // namespace fbsched::component
