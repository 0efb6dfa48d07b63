// SPDX-License-Identifier: Apache-2.0
// fbsched-logger: writes a distributed run's traces and summary (docs/deploy.md).
#include "fbsched/component/main.hpp"

#include "fbsched/nodes/policies.hpp"

int main(int argc, char** argv) {
  using namespace fbsched;
  auto cli = component::component_cli(
      "fbsched-logger",
      "The logger: records one executor's run (traces, jobs, summary.json) as fbsched simulate "
      "writes it (docs/deploy.md).");
  component::add_logger_options(cli);
  return component::guarded_main(cli, argc, argv, [&] {
    auto sc = component::run_options(cli).load();
    const auto opt = component::logger_options(cli);
    const bool fs = nodes::policy_registry(sc).create(sc.scheduler.policy)->invoked();
    nodes::LoggerNode node(sc, fs, opt);
    auto participant = component::make_participant(cli, opt.id);
    return component::run_nodes("fbsched-logger", participant, {&node});
  });
}
