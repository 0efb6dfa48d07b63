// SPDX-License-Identifier: Apache-2.0
// fbsched-executor: the control-task executor with its virtual CPU (docs/deploy.md).
#include "fbsched/component/main.hpp"

#include "fbsched/nodes/policies.hpp"

namespace {
constexpr const char* kUsage =
    R"(usage: fbsched-executor --scenario FILE [--policy P] [--noise R] [--seed N]
                        [--executor-id N] [--scheduler-timeout S] [--plant-timeout S]
                        [--peer-timeout S] [--speed X] [--no-logger]
       fbsched-executor --mode realtime --scenario FILE [--scenarios A,B,...] [--executors N]
                        [--executor-id FIRST] [--speed X] [--step S] [--plant local|dds]
                        [--plant-qos PROFILE] [--out DIR] [--duration S] [--peer-timeout S]
                        [--dds-vendor V] [--dds-domain N] [--qos-file F] [--id NAME]
)";

int body(const std::vector<std::string>& argv) {
  using namespace fbsched;
  const auto a = component::component_args(
      argv,
      {"--executor-id", "--scheduler-timeout", "--plant-timeout", "--peer-timeout", "--speed",
       "--mode", "--executors", "--scenarios", "--plant", "--plant-qos", "--out", "--step"},
      {"--no-logger"});
  const auto run = component::run_options(a);
  const auto opt = component::executor_options(a);
  std::vector<config::Scenario> scenarios;
  for (const auto& f : component::split_list(a.get("--scenarios").value_or("")))
    if (!f.empty()) scenarios.push_back(run.load(f));
  if (scenarios.empty()) scenarios.push_back(run.load());
  const auto registry = nodes::policy_registry();
  nodes::ExecutorNode node(std::move(scenarios), registry, opt);
  auto participant = component::make_participant(a, opt.id);
  return component::run_nodes("fbsched-executor", participant, {&node});
}
}  // namespace

int main(int argc, char** argv) {
  return fbsched::component::guarded_main("fbsched-executor", kUsage, argc, argv, body);
}
