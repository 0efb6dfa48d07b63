// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reference trajectories: a point in R^d as a function of time, one
// coordinate per control loop.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace fbsched::core {

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// Number of coordinates.
  [[nodiscard]] virtual std::size_t dimension() const noexcept = 0;
  /// Writes the reference at time t into out (size dimension()).
  virtual void at(double t, double* out) const noexcept = 0;
  [[nodiscard]] std::vector<double> at(double t) const {
    std::vector<double> v(dimension());
    at(t, v.data());
    return v;
  }
};

/// A circular arc in the plane at constant angular speed, from start_angle at
/// t0 to end_angle at t0 + duration (radians), held at its ends outside that.
/// The paper's target: centre (1, 0), radius 1, from pi to 0 over 4 s.
struct ArcSpec {
  double cx = 1.0, cy = 0.0, radius = 1.0;
  double start_angle = 3.141592653589793, end_angle = 0.0;
  double t0 = 0.0, duration = 4.0;
};
[[nodiscard]] std::unique_ptr<Trajectory> make_arc(const ArcSpec& s);

/// Piecewise-linear through (t_k, p_k), strictly increasing t_k, held outside.
struct Waypoint {
  double t;
  std::vector<double> p;
};
/// Throws std::invalid_argument for unsorted times or mismatched dimensions.
[[nodiscard]] std::unique_ptr<Trajectory> make_waypoints(std::vector<Waypoint> w);

/// Per-coordinate offset + amplitude * sin(2 pi f t + phase).
struct SineAxis {
  double offset = 0.0, amplitude = 0.0, frequency = 0.0, phase = 0.0;
};
[[nodiscard]] std::unique_ptr<Trajectory> make_sines(std::vector<SineAxis> axes);

}  // namespace fbsched::core
