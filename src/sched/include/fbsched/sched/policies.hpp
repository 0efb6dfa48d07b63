// SPDX-License-Identifier: Apache-2.0
#pragma once
// The built-in policies: open loop, ideal (eq. 4) and the fuzzy look-up table.

#include "fbsched/sched/fuzzy_table.hpp"
#include "fbsched/sched/policy.hpp"

namespace fbsched::sched {

/// Open-loop scheduling: fixed periods and no FS task.
class OpenLoopPolicy final : public Policy {
 public:
  [[nodiscard]] std::string_view name() const noexcept override { return "open"; }
  [[nodiscard]] bool invoked() const noexcept override { return false; }
  void decide(const Observation& obs, std::span<double> next) noexcept override;
};

/// Ideal feedback scheduling, eq. 4: eta = sum_i c_i/h_i(j-1) / (U_R - U_others),
/// from the true execution times. If U_others >= U_R the periods go to h_max.
class IdealPolicy final : public RescalingPolicy {
 public:
  using RescalingPolicy::RescalingPolicy;
  [[nodiscard]] std::string_view name() const noexcept override { return "ideal"; }
  [[nodiscard]] bool needs_truth() const noexcept override { return true; }
  [[nodiscard]] double rescale(const Observation& obs) noexcept override;
};

/// Fuzzy feedback scheduling by look-up table (paper §4, Table 2):
/// e = U_R - Û, ec = e(j) - e(j-1), eta = 1 + GRF * T[q(GE e)][q(GEC ec)].
/// At the first invocation ec = 0 (e(j-1) taken as e(j)), or e(0) with FirstEc::error.
class FuzzyTablePolicy : public RescalingPolicy {
 public:
  FuzzyTablePolicy(PolicySpec spec, LookupTable table);
  [[nodiscard]] std::string_view name() const noexcept override { return "ffs"; }
  [[nodiscard]] double rescale(const Observation& obs) noexcept override;
  void reset() noexcept override { has_prev_ = false; }
  [[nodiscard]] const LookupTable& table() const noexcept { return table_; }

 private:
  LookupTable table_;
  double prev_e_ = 0.0;
  bool has_prev_ = false;
};

/// Loads the table a spec names ("paper" or a path).
[[nodiscard]] LookupTable load_table(const PolicySpec& spec);

}  // namespace fbsched::sched
