// SPDX-License-Identifier: Apache-2.0
#pragma once
// The plant simulator: one LTI plant per loop, advanced exactly between the
// executor's events, with each loop's output recorded on a fixed time grid.

#include <utility>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/core/lti.hpp"
#include "fbsched/sim/ports.hpp"

namespace fbsched::sim {

class PlantSim final : public PlantPort {
 public:
  /// grid_period and duration in ns; grid points are k * grid_period < duration.
  PlantSim(const std::vector<config::LoopSpec>& loops, Time grid_period, Time duration);
  explicit PlantSim(const config::Scenario& sc);

  double sample(std::size_t loop, Time t) override;
  void actuate(std::size_t loop, Time t, double u) override;
  void finish(Time t) override;

  [[nodiscard]] std::size_t loops() const noexcept { return loops_.size(); }
  [[nodiscard]] std::size_t grid_points() const noexcept { return grid_n_; }
  [[nodiscard]] Time grid_period() const noexcept { return grid_; }
  /// Recorded outputs of a loop at grid points 0..recorded-1.
  /// A loop's current state (physical coordinates).
  [[nodiscard]] std::vector<double> state(std::size_t loop) const {
    const Eigen::VectorXd x = loops_.at(loop).plant.state();
    return {x.data(), x.data() + x.size()};
  }
  [[nodiscard]] const std::vector<double>& recorded(std::size_t loop) const {
    return loops_.at(loop).grid;
  }
  /// Streams a loop's record: the outputs recorded since the last call, which
  /// the plant then forgets (recorded() then holds only what came after).
  [[nodiscard]] std::vector<double> take_recorded(std::size_t loop) {
    return std::exchange(loops_.at(loop).grid, {});
  }

 private:
  struct Loop {
    core::LtiPlant plant;
    Time t = 0;
    std::size_t next_grid = 0;
    std::vector<double> grid;
  };
  void advance_to(Loop& l, Time t);

  std::vector<Loop> loops_;
  Time grid_;
  std::size_t grid_n_;
};

}  // namespace fbsched::sim
