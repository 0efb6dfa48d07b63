// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/composed.hpp"

#include <atomic>
#include <utility>

#include "fbsched/nodes/executor.hpp"
#include "fbsched/nodes/logger.hpp"
#include "fbsched/nodes/plant.hpp"
#include "fbsched/nodes/scheduler.hpp"

namespace fbsched::nodes {

ComposedResult run_composed(const config::Scenario& sc, const sched::PolicyRegistry& registry,
                            ComposedOptions options) {
  const bool fs = registry.create(sc.scheduler.policy)->invoked();
  // Each composed run gets a bus of its own, so runs on several threads never meet.
  static std::atomic<std::uint32_t> next{0};
  transport::ParticipantOptions po;
  po.vendor = "inproc";
  po.domain_id = next.fetch_add(1) % 233;
  po.name = "composed";
  transport::Participant participant(po);

  PlantNode plant(sc, {});
  SchedulerNode scheduler(sc, registry, {});
  LoggerOptions lo;
  lo.out = std::move(options.out);
  lo.program = "fbsched simulate --composed";
  lo.execution = "composed";
  LoggerNode logger(sc, fs, lo);
  ExecutorOptions eo;
  eo.log_jobs = options.log_jobs;
  ExecutorNode executor({sc}, registry, eo);

  node::RuntimeOptions ro;
  ro.print_status = false;
  node::NodeRuntime runtime(participant, ro);
  // The executor waits for the others at its start: they come first.
  runtime.add(plant);
  if (fs) runtime.add(scheduler);
  runtime.add(logger);
  runtime.add(executor);
  ComposedResult r;
  r.report = runtime.run();
  r.result = logger.take_result();
  return r;
}

}  // namespace fbsched::nodes
