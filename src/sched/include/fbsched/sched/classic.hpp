// SPDX-License-Identifier: Apache-2.0
#pragma once
// Three classic feedback-scheduling policies from the literature, behind the
// same interface as the paper's (docs/policies.md gives each one's equations,
// parameters, tuning and source):
//  - fcu:     Lu, Stankovic, Tao, Son, "Feedback control real-time scheduling:
//             framework, modeling, and algorithms", Real-Time Systems 23 (2002):
//             a PI utilisation controller whose actuator is the requested
//             utilisation change, applied by rescaling the control periods;
//  - elastic: Buttazzo, Lipari, Abeni, "Elastic task model for adaptive rate
//             control", RTSS 1998: the control periods compressed within
//             [h_nominal, h_max] by elastic coefficients to fit the bound;
//  - fbff:    Cervin, Eker, Bernhardsson, Årzén, "Feedback-feedforward
//             scheduling of control tasks", Real-Time Systems 23 (2002):
//             periods rescaled from measured execution times (feedback) and the
//             non-control load's announced mode (feedforward).
// Unlike the paper's premise, all three read the kernel's measured execution
// times (Observation::exec_times).

#include <span>
#include <vector>

#include "fbsched/sched/policy.hpp"

namespace fbsched::sched {

/// The execution-time estimate of each control task from the kernel's
/// measurements: c^ = the first measurement, then c^ <- lambda c^ + (1 - lambda) c
/// for each report in which the task completed a job (c > 0).
class ExecEstimate {
 public:
  explicit ExecEstimate(double lambda) : lambda_(lambda) {}
  /// Takes one report's measurements (the first `n` tasks).
  void update(std::span<const double> measured, std::size_t n) noexcept;
  /// True once every one of the first `n` tasks has an estimate.
  [[nodiscard]] bool ready(std::size_t n) const noexcept;
  [[nodiscard]] double at(std::size_t i) const noexcept { return i < c_.size() ? c_[i] : 0.0; }
  void reset() noexcept { c_.assign(c_.size(), 0.0); }

 private:
  double lambda_;
  std::vector<double> c_;  // 0: no estimate yet (a job's execution time is > 0)
};

/// FC-U: e = U_R - Û, dB(j) = kp (e(j) - e(j-1)) + ki e(j) (ec(0) = 0), the
/// control tasks' requested utilisation B(j) = B^ + dB(j) with B^ = sum c^_i / h_i(j-1)
/// (Û before every task has an estimate), eta = B^ / B(j) (h_max if B(j) <= 0).
class FcuPolicy final : public RescalingPolicy {
 public:
  explicit FcuPolicy(PolicySpec spec);
  [[nodiscard]] std::string_view name() const noexcept override { return "fcu"; }
  [[nodiscard]] double rescale(const Observation& obs) noexcept override;
  void reset() noexcept override;

 private:
  ExecEstimate est_;
  double prev_e_ = 0.0;
  bool has_prev_ = false;
};

/// Elastic compression: U_o = max(0, Û - sum c^_i / h_i(j-1)), U_d = U_R - U_o;
/// U_i0 = c^_i / h_nominal_i, U_i,min = c^_i / h_max_i; if sum U_i0 <= U_d the
/// nominal periods, if sum U_i,min >= U_d the maximal ones, otherwise Buttazzo
/// et al.'s compression U_i = U_i0 - (U_v0 - U_d + U_f) e_i / E_v, iterated as
/// tasks reach U_i,min; h_i = c^_i / U_i. Holds the periods until every task
/// has an estimate.
class ElasticPolicy final : public Policy {
 public:
  explicit ElasticPolicy(PolicySpec spec);
  [[nodiscard]] std::string_view name() const noexcept override { return "elastic"; }
  void decide(const Observation& obs, std::span<double> next) noexcept override;
  void reset() noexcept override { est_.reset(); }
  [[nodiscard]] const PolicySpec& spec() const noexcept { return spec_; }

 private:
  PolicySpec spec_;
  ExecEstimate est_;
  std::vector<double> u_;    // per task: utilisation being assigned
  std::vector<char> fixed_;  // per task: at U_min (or rigid)
};

/// Feedback-feedforward: U_sp = U_R - load_utilisation (the non-control load's
/// announced mode, fed forward), U_nom = sum c^_i / h_nominal_i (measured, fed
/// back), h_i = min(h_max_i, h_nominal_i U_nom / U_sp) (h_max if U_sp <= 0).
/// Holds the periods until every task has an estimate.
class FbffPolicy final : public Policy {
 public:
  explicit FbffPolicy(PolicySpec spec);
  [[nodiscard]] std::string_view name() const noexcept override { return "fbff"; }
  void decide(const Observation& obs, std::span<double> next) noexcept override;
  void reset() noexcept override { est_.reset(); }

 private:
  PolicySpec spec_;
  ExecEstimate est_;
};

/// Adds fcu, elastic and fbff. Their factories throw PolicyError for a bad
/// setting (h_nominal missing, lambda outside [0, 1), a negative coefficient).
void register_classic_policies(PolicyRegistry& registry);

}  // namespace fbsched::sched
