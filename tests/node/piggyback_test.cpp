// SPDX-License-Identifier: Apache-2.0
// One exchange per control job (issue 13): in lockstep, a job's actuation
// rides on its loop's next sample request instead of going as an
// ActuatorCommand of its own; only the actuations still held at the end go
// on their own. The outputs stay those of the in-process runner (composed_test).
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "fbsched/node/runtime.hpp"
#include "fbsched/nodes/executor.hpp"
#include "fbsched/nodes/logger.hpp"
#include "fbsched/nodes/plant.hpp"
#include "fbsched/nodes/policies.hpp"
#include "fbsched/nodes/scheduler.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/sim/simulate.hpp"
#include "support.hpp"

namespace {

using namespace fbsched;

TEST(Piggyback, EveryActuationRidesOnTheNextSampleRequestOfItsLoopButTheLastOnes) {
  const auto sc = test::paper();
  const auto registry = nodes::policy_registry();
  auto participant = test::inproc(165);
  // Taps on both executor -> plant topics, keeping every sample.
  auto requests = participant.create_reader<msg::PlantSampleRequest>(
      transport::topics::plant_sample_request,
      test::keep_all(participant.qos().for_topic(transport::topics::plant_sample_request)));
  auto actuations = participant.create_reader<msg::ActuatorCommand>(
      transport::topics::actuator_command,
      test::keep_all(participant.qos().for_topic(transport::topics::actuator_command)));

  nodes::PlantNode plant(sc, {});
  nodes::SchedulerNode scheduler(sc, registry, {});
  nodes::LoggerNode logger(sc, true, {});
  nodes::ExecutorNode executor({sc}, registry, {});
  node::RuntimeOptions ro;
  ro.print_status = false;
  node::NodeRuntime runtime(participant, ro);
  runtime.add(plant);
  runtime.add(scheduler);
  runtime.add(logger);
  runtime.add(executor);
  ASSERT_TRUE(runtime.run().all_completed());
  const auto result = logger.take_result();
  ASSERT_TRUE(result.has_value());
  // The same run as in process (composed_test compares every trace).
  EXPECT_EQ(report::summary_json(result->summary),
            report::summary_json(sim::simulate(sc, registry).summary));

  std::vector<transport::Sample<msg::PlantSampleRequest>> rq;
  std::vector<transport::Sample<msg::ActuatorCommand>> ac;
  while (requests.take(rq) > 0) {  // up to 256 a call
  }
  while (actuations.take(ac) > 0) {
  }
  // Per loop: the actuation seqs in the order they went, and how.
  std::map<std::uint32_t, std::vector<std::uint64_t>> carried, alone;
  std::map<std::uint32_t, std::uint64_t> requests_per_loop;
  for (const auto& s : rq) {
    if (!s.info.valid_data || s.data.seq == wire::kProbeSeq) continue;
    ++requests_per_loop[s.data.loop_id];
    if (s.data.carried_seq != 0) {
      carried[s.data.loop_id].push_back(s.data.carried_seq);
      // It names the actuation it carries as the one to apply before answering.
      EXPECT_EQ(s.data.actuation_seq, s.data.carried_seq);
      EXPECT_EQ(s.data.carried_u.size(), 1u);
    }
  }
  for (const auto& s : ac)
    if (s.info.valid_data && s.data.seq != wire::kProbeSeq)
      alone[s.data.loop_id].push_back(s.data.seq);

  ASSERT_EQ(requests_per_loop.size(), sc.loops.size());
  std::uint64_t all_requests = 0;
  for (std::uint32_t l = 0; l < sc.loops.size(); ++l) {
    const auto& c = carried[l];
    const auto& a = alone[l];
    all_requests += requests_per_loop[l];
    // Every request after the loop's first carries the previous job's actuation: 1, 2, ...
    ASSERT_EQ(c.size(), requests_per_loop[l] - 1) << "loop " << l;
    for (std::size_t k = 0; k < c.size(); ++k) ASSERT_EQ(c[k], k + 1) << "loop " << l;
    // At most the last actuation goes alone, at the end of the run.
    ASSERT_LE(a.size(), 1u) << "loop " << l;
    if (!a.empty()) {
      EXPECT_EQ(a[0], c.size() + 1) << "loop " << l;
    }
  }
  // One request per control job: the starts of the control tasks' jobs in process (2266 here).
  const auto direct = sim::simulate(sc, registry, {true});
  std::uint64_t starts = 0;
  for (const auto& e : direct.jobs)
    for (const std::size_t i : sc.control_tasks())
      if (e.task == i && e.kind == kernel::EventKind::start) ++starts;
  EXPECT_EQ(starts, 2266u);
  EXPECT_EQ(all_requests, starts);
}

}  // namespace
