// SPDX-License-Identifier: Apache-2.0
// A policy plug-in (docs/plugins.md): the policy `load-ratio` rescales the
// control periods by the measured load over the set point,
//   eta(j) = clamp(Û(j) / U_R, 0.5, 1.5),   h_i(j) = min(h_i,max, eta(j) h_i(j-1)),
// the measured-utilisation counterpart of the paper's eq. 4, within the
// fuzzy scheduler's output range. Build it against an installed fbsched:
//   cmake -S . -B build -DCMAKE_PREFIX_PATH=/opt/fbsched && cmake --build build
// and run it: fbsched simulate paper.yaml --policy-plugin build/libload_ratio_policy.so
#include <algorithm>

#include "fbsched/plugin/policy_plugin.hpp"

namespace {

class LoadRatioPolicy final : public fbsched::sched::RescalingPolicy {
 public:
  // The factory passes the scenario's policy settings (U_R, h_max, ...).
  explicit LoadRatioPolicy(const fbsched::sched::PolicySpec& spec) : RescalingPolicy(spec) {
    if (!(spec.u_ref > 0.0)) throw fbsched::sched::PolicyError("load-ratio needs U_R > 0");
  }
  [[nodiscard]] std::string_view name() const noexcept override { return "load-ratio"; }
  // Called once per FS invocation; no allocation, no I/O, never throws.
  [[nodiscard]] double rescale(const fbsched::sched::Observation& obs) noexcept override {
    return std::clamp(obs.measured_utilisation / spec().u_ref, 0.5, 1.5);
  }
};

}  // namespace

FBSCHED_POLICY_PLUGIN(
    LoadRatioPolicy, "load-ratio",
    "eta = clamp(U_measured / U_R, 0.5, 1.5): periods scaled by the measured load")
