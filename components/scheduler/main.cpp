// SPDX-License-Identifier: Apache-2.0
// fbsched-scheduler: the feedback scheduler as an independent process (docs/deploy.md).
#include "fbsched/component/main.hpp"

#include "fbsched/nodes/policies.hpp"

int main(int argc, char** argv) {
  using namespace fbsched;
  auto cli = component::component_cli(
      "fbsched-scheduler",
      "The feedback scheduler: answers each executor's utilisation report with new task "
      "periods from the scenario's policy (docs/deploy.md).");
  component::add_scheduler_options(cli);
  return component::guarded_main(cli, argc, argv, [&] {
    auto sc = component::run_options(cli).load();
    const auto opt = component::scheduler_options(cli);
    const auto registry = nodes::policy_registry(sc);
    nodes::SchedulerNode node(sc, registry, opt);
    auto participant = component::make_participant(cli, opt.id);
    return component::run_nodes("fbsched-scheduler", participant, {&node});
  });
}
