// SPDX-License-Identifier: Apache-2.0
#pragma once
// Policy ffs-online: the fuzzy scheduler by full Mamdani inference at every
// invocation, with no look-up table (paper Figure 3(a)).

#include "fbsched/fuzzy/design.hpp"
#include "fbsched/sched/policy.hpp"

namespace fbsched::fuzzy {

/// What the online controller is fed.
enum class OnlineInputs {
  /// GE*e and GEC*ec unrounded (saturated at +-6), and the raw centroid as
  /// output: the controller the table approximates. The default.
  continuous,
  /// quantise() on the inputs and round_output() on the output: by
  /// construction the same decisions as `ffs` with the table generated from
  /// the same design, at the cost of inference. For tests and benchmarks.
  quantised,
};

/// e = U_R - Û, ec = e(j) - e(j-1) (0 at the first invocation), as `ffs`;
/// eta = 1 + GRF * RF(e, ec) by fuzzylite. Not thread-safe. rescale() never
/// throws: if fuzzylite fails or no rule fires, eta = 1 (periods kept).
/// fuzzylite allocates inside each inference, so unlike `ffs` this policy is
/// not allocation-free on the hot path.
class FuzzyOnlinePolicy final : public sched::RescalingPolicy {
 public:
  FuzzyOnlinePolicy(sched::PolicySpec spec, Design design,
                    OnlineInputs inputs = OnlineInputs::continuous);
  [[nodiscard]] std::string_view name() const noexcept override { return "ffs-online"; }
  [[nodiscard]] double rescale(const sched::Observation& obs) noexcept override;
  void reset() noexcept override { has_prev_ = false; }
  [[nodiscard]] OnlineInputs inputs() const noexcept { return inputs_; }

 private:
  Design design_;
  OnlineInputs inputs_;
  double prev_e_ = 0.0;
  bool has_prev_ = false;
};

/// Adds `ffs-online` to a registry. PolicySpec::design names the FLL or FIS
/// file; empty means the shipped paper design. A bad design makes create()
/// throw sched::PolicyError carrying the DesignError message (file and problem).
void register_policies(sched::PolicyRegistry& registry);

}  // namespace fbsched::fuzzy
