// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sched/classic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace fbsched::sched {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double h_max_of(const PolicySpec& s, const Observation& obs, std::size_t i) noexcept {
  return i < s.h_max.size() ? s.h_max[i] : obs.periods[i];
}

void check(const PolicySpec& s, bool needs_nominal) {
  if (!(s.exec_lambda >= 0.0 && s.exec_lambda < 1.0))
    throw PolicyError("policy " + s.name + ": exec_lambda must lie in [0, 1), got " +
                      std::to_string(s.exec_lambda));
  if (needs_nominal && s.h_nominal.size() != s.h_max.size())
    throw PolicyError("policy " + s.name + " needs the nominal period of each control task (" +
                      std::to_string(s.h_max.size()) + " h_max, " +
                      std::to_string(s.h_nominal.size()) + " nominal)");
  for (const double e : s.elastic)
    if (!(e >= 0.0 && std::isfinite(e)))
      throw PolicyError("policy " + s.name + ": elastic coefficients must be >= 0");
  if (!s.elastic.empty() && s.elastic.size() != s.h_max.size())
    throw PolicyError("policy " + s.name + ": " + std::to_string(s.elastic.size()) +
                      " elastic coefficients for " + std::to_string(s.h_max.size()) +
                      " control tasks");
  if (!std::isfinite(s.fcu_kp) || !std::isfinite(s.fcu_ki))
    throw PolicyError("policy " + s.name + ": fcu gains must be finite");
}

}  // namespace

void ExecEstimate::update(std::span<const double> measured, std::size_t n) noexcept {
  if (c_.size() < n) c_.resize(n, 0.0);  // once, at the first report
  for (std::size_t i = 0; i < n && i < measured.size(); ++i) {
    const double m = measured[i];
    if (!(m > 0.0) || !std::isfinite(m)) continue;  // no job completed: keep the estimate
    c_[i] = c_[i] > 0.0 ? lambda_ * c_[i] + (1.0 - lambda_) * m : m;
  }
}

bool ExecEstimate::ready(std::size_t n) const noexcept {
  if (c_.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (!(c_[i] > 0.0)) return false;
  return true;
}

// --- fcu -------------------------------------------------------------------

FcuPolicy::FcuPolicy(PolicySpec spec)
    : RescalingPolicy(std::move(spec)), est_(RescalingPolicy::spec().exec_lambda) {}

double FcuPolicy::rescale(const Observation& obs) noexcept {
  const std::size_t n = obs.periods.size();
  est_.update(obs.exec_times, n);
  const double e = spec().u_ref - obs.measured_utilisation;
  const double ec = has_prev_ ? e - prev_e_ : 0.0;
  prev_e_ = e;
  has_prev_ = true;
  double b = obs.measured_utilisation;
  if (est_.ready(n)) {
    b = 0.0;
    for (std::size_t i = 0; i < n; ++i) b += est_.at(i) / obs.periods[i];
  }
  const double requested = b + spec().fcu_kp * ec + spec().fcu_ki * e;
  if (!(requested > 0.0)) return kInf;  // nothing left for the control tasks: h_max
  return b / requested;
}

void FcuPolicy::reset() noexcept {
  est_.reset();
  has_prev_ = false;
}

// --- elastic ---------------------------------------------------------------

ElasticPolicy::ElasticPolicy(PolicySpec spec) : spec_(std::move(spec)), est_(spec_.exec_lambda) {}

void ElasticPolicy::decide(const Observation& obs, std::span<double> next) noexcept {
  const std::size_t n = obs.periods.size();
  est_.update(obs.exec_times, n);
  if (!est_.ready(n) || spec_.h_nominal.size() < n) {
    std::copy(obs.periods.begin(), obs.periods.end(), next.begin());
    return;
  }
  if (u_.size() != n) {  // once: the task count is fixed for a run
    u_.assign(n, 0.0);
    fixed_.assign(n, 0);
  }
  double control = 0.0, u0 = 0.0, umin = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    control += est_.at(i) / obs.periods[i];
    u0 += est_.at(i) / spec_.h_nominal[i];
    umin += est_.at(i) / h_max_of(spec_, obs, i);
  }
  const double others = std::max(0.0, obs.measured_utilisation - control);
  const double ud = spec_.u_ref - others;
  const auto coeff = [&](std::size_t i) { return spec_.elastic.empty() ? 1.0 : spec_.elastic[i]; };
  if (u0 <= ud) {
    for (std::size_t i = 0; i < n; ++i) next[i] = spec_.h_nominal[i];
    return;
  }
  if (umin >= ud) {
    for (std::size_t i = 0; i < n; ++i) next[i] = h_max_of(spec_, obs, i);
    return;
  }
  // Buttazzo et al.'s compression: rigid tasks (e = 0) keep U_i0; a task
  // compressed below U_i,min is fixed there and the rest is shared again.
  for (std::size_t i = 0; i < n; ++i) {
    fixed_[i] = coeff(i) > 0.0 ? 0 : 1;
    u_[i] = est_.at(i) / spec_.h_nominal[i];
  }
  for (bool done = false; !done;) {
    double uf = 0.0, uv0 = 0.0, ev = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed_[i] != 0) {
        uf += u_[i];
      } else {
        uv0 += est_.at(i) / spec_.h_nominal[i];
        ev += coeff(i);
      }
    }
    done = true;
    if (!(ev > 0.0)) break;  // everything rigid or at its minimum
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed_[i] != 0) continue;
      const double ui0 = est_.at(i) / spec_.h_nominal[i];
      const double ui = ui0 - (uv0 - ud + uf) * coeff(i) / ev;
      const double lo = est_.at(i) / h_max_of(spec_, obs, i);
      if (ui < lo) {
        u_[i] = lo;
        fixed_[i] = 1;
        done = false;
      } else {
        u_[i] = ui;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    next[i] = std::min(h_max_of(spec_, obs, i), std::max(spec_.h_nominal[i], est_.at(i) / u_[i]));
}

// --- fbff ------------------------------------------------------------------

FbffPolicy::FbffPolicy(PolicySpec spec) : spec_(std::move(spec)), est_(spec_.exec_lambda) {}

void FbffPolicy::decide(const Observation& obs, std::span<double> next) noexcept {
  const std::size_t n = obs.periods.size();
  est_.update(obs.exec_times, n);
  if (!est_.ready(n) || spec_.h_nominal.size() < n) {
    std::copy(obs.periods.begin(), obs.periods.end(), next.begin());
    return;
  }
  double unom = 0.0;
  for (std::size_t i = 0; i < n; ++i) unom += est_.at(i) / spec_.h_nominal[i];
  const double usp = spec_.u_ref - obs.load_utilisation;
  for (std::size_t i = 0; i < n; ++i) {
    const double hmax = h_max_of(spec_, obs, i);
    next[i] = usp > 0.0 ? std::min(hmax, spec_.h_nominal[i] * unom / usp) : hmax;
  }
}

void register_classic_policies(PolicyRegistry& registry) {
  registry.add("fcu", [](const PolicySpec& s) {
    check(s, false);
    return std::make_unique<FcuPolicy>(s);
  });
  registry.add("elastic", [](const PolicySpec& s) {
    check(s, true);
    return std::make_unique<ElasticPolicy>(s);
  });
  registry.add("fbff", [](const PolicySpec& s) {
    check(s, true);
    return std::make_unique<FbffPolicy>(s);
  });
}

}  // namespace fbsched::sched
