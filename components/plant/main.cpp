// SPDX-License-Identifier: Apache-2.0
// fbsched-plant: the plant simulator (docs/deploy.md).
#include "fbsched/component/main.hpp"

int main(int argc, char** argv) {
  using namespace fbsched;
  auto cli = component::component_cli(
      "fbsched-plant",
      "The plant simulator: integrates the scenario's plants and answers the executor's "
      "control outputs with their sampled states (docs/deploy.md).");
  component::add_plant_options(cli);
  return component::guarded_main(cli, argc, argv, [&] {
    const auto sc = component::run_options(cli).load();
    const auto opt = component::plant_options(cli);
    nodes::PlantNode node(sc, opt);
    auto participant = component::make_participant(cli, opt.id);
    return component::run_nodes("fbsched-plant", participant, {&node});
  });
}
