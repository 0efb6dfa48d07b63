#pragma once
// Real-time mode (issue 6): executors paced by the wall clock that never wait
// on the scheduler, and fleets: one process hosting many virtual executors,
// each with its own executor id, scenario and seed, all steered by one
// scheduler over keyed instances (docs/realtime.md).

#include <filesystem>
#include <string>
#include <vector>

#include "fbsched/component/runtime.hpp"

namespace fbsched::component {

struct RealtimeOptions {
  /// Scenario and overrides for every executor; `scenarios` (if given) cycles
  /// over the executors instead, executor k getting seed + k.
  RunOptions run;
  std::vector<std::filesystem::path> scenarios;
  /// Executor ids first_id .. first_id + executors - 1.
  std::uint32_t first_id = 1;
  std::uint32_t executors = 1;
  /// Virtual seconds per wall second (1 = real time).
  double speed = 1.0;
  /// Wall step of the pacing loop [s]: virtual time advances in steps of speed * step.
  double step = 0.001;
  /// Plant: "local" (in this process, exact) or "dds" (a real-time fbsched-plant).
  std::string plant = "local";
  /// QoS profile of the plant's output samples (both sides must agree).
  std::string plant_qos = "sample_realtime";
  /// Write each executor's traces and summary under out/executor-<id>/, and out/fleet.csv.
  std::filesystem::path out;
  /// Wait for a scheduler at start [s]; 0 starts without one (fallback until it comes).
  double peer_timeout = 15.0;
  /// Listen this long at start for live executors using our ids [s].
  double collision_window = 1.5;
  /// Spread the executors' FS phases over one T_FS (by executor id), so a
  /// fleet's reports do not all reach the scheduler at the same instant.
  bool stagger = true;
};

int run_realtime_executor(const RealtimeOptions& opt, transport::Participant& participant,
                          const std::string& id);

/// Percentile (0..100) of a sample, by nearest rank; NaN if empty.
[[nodiscard]] double percentile(std::vector<double> v, double p);

}  // namespace fbsched::component
