// SPDX-License-Identifier: Apache-2.0
// fbsched-logger: writes a distributed run's traces and summary (docs/deploy.md).
#include "fbsched/component/main.hpp"

#include "fbsched/nodes/policies.hpp"

namespace {
constexpr const char* kUsage =
    R"(usage: fbsched-logger --scenario FILE --out DIR [--policy P] [--noise R] [--seed N]
                      [--executor-id N] [--drain-timeout S] [--start-timeout S]
                      [--dds-vendor V] [--dds-domain N] [--qos-file F] [--id NAME]
)";

int body(const std::vector<std::string>& argv) {
  using namespace fbsched;
  const auto a = component::component_args(
      argv, {"--out", "--executor-id", "--drain-timeout", "--start-timeout"});
  const auto sc = component::run_options(a).load();
  const auto opt = component::logger_options(a);
  const bool fs = nodes::policy_registry().create(sc.scheduler.policy)->invoked();
  nodes::LoggerNode node(sc, fs, opt);
  auto participant = component::make_participant(a, opt.id);
  return component::run_nodes("fbsched-logger", participant, {&node});
}
}  // namespace

int main(int argc, char** argv) {
  return fbsched::component::guarded_main("fbsched-logger", kUsage, argc, argv, body);
}
