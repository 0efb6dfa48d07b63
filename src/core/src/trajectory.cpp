// SPDX-License-Identifier: Apache-2.0
#include "fbsched/core/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fbsched::core {
namespace {

class Arc final : public Trajectory {
 public:
  explicit Arc(ArcSpec s) : s_(s) {}
  std::size_t dimension() const noexcept override { return 2; }
  void at(double t, double* out) const noexcept override {
    const double f = s_.duration > 0.0 ? std::clamp((t - s_.t0) / s_.duration, 0.0, 1.0) : 1.0;
    const double th = s_.start_angle + (s_.end_angle - s_.start_angle) * f;
    out[0] = s_.cx + s_.radius * std::cos(th);
    out[1] = s_.cy + s_.radius * std::sin(th);
  }

 private:
  ArcSpec s_;
};

class Waypoints final : public Trajectory {
 public:
  explicit Waypoints(std::vector<Waypoint> w) : w_(std::move(w)) {}
  std::size_t dimension() const noexcept override { return w_.front().p.size(); }
  void at(double t, double* out) const noexcept override {
    const std::size_t d = dimension();
    if (t <= w_.front().t || w_.size() == 1) {
      std::copy_n(w_.front().p.begin(), d, out);
      return;
    }
    if (t >= w_.back().t) {
      std::copy_n(w_.back().p.begin(), d, out);
      return;
    }
    const auto hi = std::upper_bound(w_.begin(), w_.end(), t,
                                     [](double v, const Waypoint& p) { return v < p.t; });
    const auto lo = hi - 1;
    const double f = (t - lo->t) / (hi->t - lo->t);
    for (std::size_t i = 0; i < d; ++i) out[i] = lo->p[i] + f * (hi->p[i] - lo->p[i]);
  }

 private:
  std::vector<Waypoint> w_;
};

class Sines final : public Trajectory {
 public:
  explicit Sines(std::vector<SineAxis> a) : a_(std::move(a)) {}
  std::size_t dimension() const noexcept override { return a_.size(); }
  void at(double t, double* out) const noexcept override {
    for (std::size_t i = 0; i < a_.size(); ++i)
      out[i] =
          a_[i].offset +
          a_[i].amplitude * std::sin(2.0 * std::numbers::pi * a_[i].frequency * t + a_[i].phase);
  }

 private:
  std::vector<SineAxis> a_;
};

}  // namespace

std::unique_ptr<Trajectory> make_arc(const ArcSpec& s) {
  return std::make_unique<Arc>(s);
}

std::unique_ptr<Trajectory> make_waypoints(std::vector<Waypoint> w) {
  if (w.empty()) throw std::invalid_argument("waypoints: need at least one point");
  const std::size_t d = w.front().p.size();
  if (d == 0) throw std::invalid_argument("waypoints: points need at least one coordinate");
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i].p.size() != d)
      throw std::invalid_argument("waypoints: point " + std::to_string(i) + " has " +
                                  std::to_string(w[i].p.size()) + " coordinates, expected " +
                                  std::to_string(d));
    if (i > 0 && !(w[i].t > w[i - 1].t))
      throw std::invalid_argument("waypoints: times must increase strictly (point " +
                                  std::to_string(i) + ")");
  }
  return std::make_unique<Waypoints>(std::move(w));
}

std::unique_ptr<Trajectory> make_sines(std::vector<SineAxis> axes) {
  if (axes.empty()) throw std::invalid_argument("sine: need at least one axis");
  return std::make_unique<Sines>(std::move(axes));
}

}  // namespace fbsched::core
