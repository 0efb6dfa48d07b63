#pragma once
// The plant simulator as a DDS component: one sim::PlantSim per executor,
// answering lockstep sample requests and applying actuations in order, and
// publishing every loop's output on the grid (fbsched/plant_trace).

#include "fbsched/component/runtime.hpp"

namespace fbsched::component {

struct PlantOptions {
  RunOptions run;
  /// Exit when every executor that started a run has ended it (else run until stopped).
  bool exit_after_run = true;
  /// Give up if no executor starts a run within this many wall seconds.
  double start_timeout = 30.0;
  /// Hold the handshake until a logger subscribes to the grid trace.
  bool require_logger = true;
  /// Real time (issue 6): integrate by the wall clock and publish every
  /// loop's output `rate` times per wall second with QoS profile `qos`.
  bool realtime = false;
  double rate = 1000.0;
  std::string qos = "sample_realtime";
};

int run_plant(const PlantOptions& opt, transport::Participant& participant, const std::string& id);
int run_realtime_plant(const PlantOptions& opt, transport::Participant& participant,
                       const std::string& id);

}  // namespace fbsched::component
