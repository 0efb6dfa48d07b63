// SPDX-License-Identifier: Apache-2.0
#pragma once
// A lockstep run of the real plant, logger and executor nodes with a
// scripted scheduler, on a FakeClock over the in-process transport.

#include "fbsched/node/runtime.hpp"
#include "fbsched/nodes/executor.hpp"
#include "fbsched/nodes/logger.hpp"
#include "fbsched/nodes/plant.hpp"
#include "fbsched/nodes/policies.hpp"
#include "support.hpp"

namespace fbsched::test {

inline const std::vector<double> kAnswer{0.004, 0.005};  // what the scripted scheduler commands
inline const std::vector<double> kHMax{0.007, 0.007};
inline const std::vector<double> kInitial{0.003, 0.004};

inline config::Scenario ffs_paper(double duration = 4.0) {
  auto sc = paper();
  sc.scheduler.policy.name = "ffs";
  sc.duration = duration;
  return sc;
}

struct Lockstep {
  explicit Lockstep(std::uint32_t domain, config::Scenario scenario, nodes::ExecutorOptions eo = {},
                    nodes::LoggerOptions lo = {})
      : participant(inproc(domain)),
        sc(std::move(scenario)),
        status(participant),
        plant(sc, {}),
        logger(sc, true, std::move(lo)),
        executor({sc}, registry, eo) {}

  /// Runs plant, `scheduler` (if any), logger and executor to their end.
  node::RunReport run(node::Node* scheduler) {
    node::RuntimeOptions ro;
    ro.clock = &clock;
    ro.print_status = false;
    node::NodeRuntime rt(participant, ro);
    rt.add(plant);
    if (scheduler) rt.add(*scheduler);
    rt.add(logger);
    rt.add(executor);
    return rt.run();
  }
  static const node::NodeReport& of(const node::RunReport& r, const std::string& id) {
    for (const auto& n : r.nodes)
      if (n.id == id) return n;
    throw std::runtime_error("no node " + id);
  }

  node::FakeClock clock;
  transport::Participant participant;
  sched::PolicyRegistry registry = nodes::policy_registry();
  config::Scenario sc;
  StatusLog status;
  nodes::PlantNode plant;
  nodes::LoggerNode logger;
  nodes::ExecutorNode executor;
};

}  // namespace fbsched::test
