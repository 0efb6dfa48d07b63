// SPDX-License-Identifier: Apache-2.0
// Plug-ins the loader must refuse, one per BAD_PLUGIN value (tests/plugin).
#include "fbsched/plugin/policy_plugin.hpp"

namespace {
class Keep final : public fbsched::sched::Policy {
 public:
  explicit Keep(const fbsched::sched::PolicySpec& spec) {
    if (spec.u_ref > 0.9) throw fbsched::sched::PolicyError("U_R above 0.9 is refused");
  }
  [[nodiscard]] std::string_view name() const noexcept override { return "keep"; }
  void decide(const fbsched::sched::Observation& obs, std::span<double> next) noexcept override {
    std::copy(obs.periods.begin(), obs.periods.end(), next.begin());
  }
};

#if BAD_PLUGIN == 1  // an ABI from the future
constexpr fbsched::plugin::PolicyPluginInfo kInfo = [] {
  auto i = fbsched::plugin::describe_policy<Keep>("keep", "");
  i.abi = 99;
  return i;
}();
#elif BAD_PLUGIN == 2  // built against another fbsched minor version
constexpr fbsched::plugin::PolicyPluginInfo kInfo = [] {
  auto i = fbsched::plugin::describe_policy<Keep>("keep", "");
  i.fbsched_version = "0.1.4";
  return i;
}();
#elif BAD_PLUGIN == 3  // a name that clashes with a built-in policy
constexpr auto kInfo = fbsched::plugin::describe_policy<Keep>("ffs", "");
#elif BAD_PLUGIN == 4  // a constructor that throws for some settings
constexpr auto kInfo = fbsched::plugin::describe_policy<Keep>("keep", "copies the periods");
#endif
}  // namespace

#if BAD_PLUGIN == 5  // no descriptor symbol at all
extern "C" __attribute__((visibility("default"))) int not_a_policy_plugin() {
  return 0;
}
#else
extern "C" __attribute__((visibility("default"))) const fbsched::plugin::PolicyPluginInfo*
fbsched_policy_plugin() noexcept {
  return &kInfo;
}
#endif
