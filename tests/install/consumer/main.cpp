// SPDX-License-Identifier: Apache-2.0
// Runs the paper's scenario in process with the built-in policies and opens an
// in-process participant, all from an installed fbsched.
#include <iostream>
#include <string>

#include "fbsched/config/scenario.hpp"
#include "fbsched/sched/policy.hpp"
#include "fbsched/sim/simulate.hpp"
#include "fbsched/transport/transport.hpp"
#include "fbsched/version.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer SCENARIO.yaml\n";
    return 2;
  }
  try {
    const auto scenario = fbsched::config::load_scenario(argv[1]);
    const auto registry = fbsched::sched::PolicyRegistry::builtin();
    const auto result = fbsched::sim::simulate(scenario, registry);
    const auto& s = result.summary;
    std::cout << "fbsched " << fbsched::kVersion << "\n";
    std::cout << "simulated " << s.scenario << " policy " << s.policy << " duration " << s.duration
              << " invocations " << s.invocations << " mean_error " << s.mean_error << "\n";

    fbsched::transport::ParticipantOptions po;
    po.vendor = "inproc";
    po.domain_id = 7;
    po.name = "consumer";
    const fbsched::transport::Participant participant(po);
    std::cout << "participant vendor " << participant.vendor() << " domain "
              << participant.domain_id() << "\n";
    std::cout << "vendors";
    for (const auto& v : fbsched::transport::available_vendors()) std::cout << " " << v;
    std::cout << "\n";
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
