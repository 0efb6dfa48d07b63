// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sim/plant_sim.hpp"

#include <stdexcept>

namespace fbsched::sim {

PlantSim::PlantSim(const std::vector<config::LoopSpec>& loops, Time grid_period, Time duration)
    : grid_(grid_period), grid_n_(0) {
  if (grid_period <= 0) throw std::invalid_argument("plant: grid period must be > 0");
  grid_n_ = static_cast<std::size_t>((duration + grid_period - 1) / grid_period);
  for (const auto& spec : loops) {
    Loop l{core::LtiPlant(spec.plant), 0, 0, {}};
    if (!spec.initial_state.empty())
      l.plant.set_state(Eigen::Map<const Eigen::VectorXd>(
          spec.initial_state.data(), static_cast<Eigen::Index>(spec.initial_state.size())));
    l.grid.reserve(grid_n_);
    loops_.push_back(std::move(l));
  }
}

PlantSim::PlantSim(const config::Scenario& sc)
    : PlantSim(sc.loops, kernel::from_seconds(sc.sample_period),
               kernel::from_seconds(sc.duration)) {}

void PlantSim::advance_to(Loop& l, Time t) {
  if (t < l.t) throw std::invalid_argument("plant: time moved backwards");
  while (l.next_grid < grid_n_) {
    const Time g = static_cast<Time>(l.next_grid) * grid_;
    if (g > t) break;
    l.plant.advance(kernel::to_seconds(g - l.t));
    l.t = g;
    l.grid.push_back(l.plant.output0());
    ++l.next_grid;
  }
  l.plant.advance(kernel::to_seconds(t - l.t));
  l.t = t;
}

double PlantSim::sample(std::size_t loop, Time t) {
  Loop& l = loops_.at(loop);
  advance_to(l, t);
  return l.plant.output0();
}

void PlantSim::actuate(std::size_t loop, Time t, double u) {
  Loop& l = loops_.at(loop);
  advance_to(l, t);
  l.plant.set_input(u);
}

void PlantSim::finish(Time t) {
  for (Loop& l : loops_) advance_to(l, t);
}

}  // namespace fbsched::sim
