// SPDX-License-Identifier: Apache-2.0
// fbsched-scheduler: the feedback scheduler as an independent process (docs/deploy.md).
#include "fbsched/component/main.hpp"

#include "fbsched/nodes/policies.hpp"

namespace {
constexpr const char* kUsage =
    R"(usage: fbsched-scheduler --scenario FILE [--policy P] [--noise R] [--seed N]
                         [--max-decisions N]
                         [--dds-vendor V] [--dds-domain N] [--qos-file F] [--id NAME]
)";

int body(const std::vector<std::string>& argv) {
  using namespace fbsched;
  const auto a = component::component_args(argv, {"--max-decisions"});
  const auto sc = component::run_options(a).load();
  const auto opt = component::scheduler_options(a);
  const auto registry = nodes::policy_registry();
  nodes::SchedulerNode node(sc, registry, opt);
  auto participant = component::make_participant(a, opt.id);
  return component::run_nodes("fbsched-scheduler", participant, {&node});
}
}  // namespace

int main(int argc, char** argv) {
  return fbsched::component::guarded_main("fbsched-scheduler", kUsage, argc, argv, body);
}
