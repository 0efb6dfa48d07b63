// SPDX-License-Identifier: Apache-2.0
#include "fbsched/fuzzy/online_policy.hpp"

#include <cmath>
#include <memory>

#include "fbsched/fuzzy/table_gen.hpp"
#include "fbsched/sched/fuzzy_table.hpp"

namespace fbsched::fuzzy {

FuzzyOnlinePolicy::FuzzyOnlinePolicy(sched::PolicySpec spec, Design design, OnlineInputs inputs)
    : RescalingPolicy(std::move(spec)), design_(std::move(design)), inputs_(inputs) {}

double FuzzyOnlinePolicy::rescale(const sched::Observation& obs) noexcept {
  const double e = spec().u_ref - obs.measured_utilisation;
  const double ec = sched::error_change(spec(), e, has_prev_, prev_e_);
  prev_e_ = e;
  has_prev_ = true;
  try {
    double rf = 0.0;
    if (inputs_ == OnlineInputs::quantised) {
      const int qe = sched::quantise(e, spec().ge, sched::kInputLevels);
      const int qec = sched::quantise(ec, spec().gec, sched::kInputLevels);
      rf = round_output(design_.evaluate(qe, qec));
    } else {
      rf = design_.evaluate(spec().ge * e, spec().gec * ec);
    }
    return std::isfinite(rf) ? 1.0 + spec().grf * rf : 1.0;
  } catch (...) {
    // rescale() is noexcept; keeping the periods is the safe decision.
    return 1.0;
  }
}

void register_policies(sched::PolicyRegistry& registry) {
  registry.add("ffs-online", [](const sched::PolicySpec& spec) -> std::unique_ptr<sched::Policy> {
    try {
      Design design = spec.design.empty() ? Design::paper() : Design::load(spec.design);
      return std::make_unique<FuzzyOnlinePolicy>(spec, std::move(design));
    } catch (const DesignError& e) {
      throw sched::PolicyError(std::string("policy ffs-online: ") + e.what());
    }
  });
}

}  // namespace fbsched::fuzzy
