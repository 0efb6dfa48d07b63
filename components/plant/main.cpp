// SPDX-License-Identifier: Apache-2.0
// fbsched-plant: the plant simulator (docs/deploy.md).
#include "fbsched/component/main.hpp"

namespace {
constexpr const char* kUsage =
    R"(usage: fbsched-plant --scenario FILE [--policy P] [--noise R] [--seed N]
                     [--keep-running] [--no-logger] [--start-timeout S]
                     [--mode lockstep|realtime] [--rate HZ] [--qos PROFILE]
                     [--dds-vendor V] [--dds-domain N] [--qos-file F] [--id NAME]
)";

int body(const std::vector<std::string>& argv) {
  using namespace fbsched;
  const auto a = component::component_args(argv, {"--start-timeout", "--mode", "--rate", "--qos"},
                                           {"--keep-running", "--no-logger"});
  const auto sc = component::run_options(a).load();
  const auto opt = component::plant_options(a);
  nodes::PlantNode node(sc, opt);
  auto participant = component::make_participant(a, opt.id);
  return component::run_nodes("fbsched-plant", participant, {&node});
}
}  // namespace

int main(int argc, char** argv) {
  return fbsched::component::guarded_main("fbsched-plant", kUsage, argc, argv, body);
}
