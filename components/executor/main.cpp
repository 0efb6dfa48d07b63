// SPDX-License-Identifier: Apache-2.0
// fbsched-executor: the control-task executor with its virtual CPU (docs/deploy.md).
#include "fbsched/component/main.hpp"

#include "fbsched/nodes/policies.hpp"

int main(int argc, char** argv) {
  using namespace fbsched;
  auto cli = component::component_cli(
      "fbsched-executor",
      "The control-task executor with its virtual CPU: runs the scenario's tasks, reports the "
      "utilisation to the scheduler and applies its period commands (docs/deploy.md).");
  component::add_executor_options(cli);
  return component::guarded_main(cli, argc, argv, [&] {
    const auto run = component::run_options(cli);
    const auto opt = component::executor_options(cli);
    std::vector<config::Scenario> scenarios;
    for (const auto& f : component::split_list(cli.get("--scenarios").value_or("")))
      if (!f.empty()) scenarios.push_back(run.load(f));
    if (scenarios.empty()) scenarios.push_back(run.load());
    const auto registry = nodes::policy_registry(scenarios);
    nodes::ExecutorNode node(std::move(scenarios), registry, opt);
    auto participant = component::make_participant(cli, opt.id);
    return component::run_nodes("fbsched-executor", participant, {&node});
  });
}
