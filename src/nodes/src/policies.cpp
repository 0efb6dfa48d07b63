// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/policies.hpp"

#include <map>

#include "fbsched/fuzzy/online_policy.hpp"
#include "fbsched/plugin/loader.hpp"
#include "fbsched/sched/classic.hpp"
#include "fbsched/sched/policies.hpp"

namespace fbsched::nodes {
sched::PolicyRegistry policy_registry() {
  auto reg = sched::PolicyRegistry::builtin();
  fuzzy::register_policies(reg);
  sched::register_classic_policies(reg);
  return reg;
}

std::string policy_description(std::string_view name) {
  // One line per policy of policy_registry() (shown by `fbsched policies`).
  static const std::map<std::string, std::string, std::less<>> kDescriptions{
      {"open", "open loop: no feedback scheduler, the periods stay as designed"},
      {"ideal", "ideal rescaling to U_R from the true execution times (paper eq. 4)"},
      {"ffs", "fuzzy feedback scheduler, look-up table (paper Table 2; scheduler.table)"},
      {"ffs-online", "fuzzy feedback scheduler, Mamdani inference at every invocation (fuzzylite)"},
      {"fcu", "PI utilisation controller on the requested utilisation change (Lu et al. 2002)"},
      {"elastic", "elastic period compression within [nominal, h_max] (Buttazzo et al. 1998)"},
      {"fbff",
       "feedback-feedforward: measured execution times, announced load modes (Cervin et al. 2002)"},
  };
  const auto it = kDescriptions.find(name);
  return it == kDescriptions.end() ? plugin::loaded_description(name) : it->second;
}

// The extension point: policies from plug-ins, after the ones built in.
sched::PolicyRegistry policy_registry(std::span<config::Scenario> scenarios) {
  auto reg = policy_registry();
  for (auto& sc : scenarios) {
    if (sc.scheduler.policy_plugin.empty()) continue;
    const std::string name = plugin::add_policy_plugin(reg, sc.scheduler.policy_plugin);
    if (sc.scheduler.policy.name.empty()) sc.scheduler.policy.name = name;
  }
  return reg;
}

sched::PolicyRegistry policy_registry(config::Scenario& scenario) {
  return policy_registry(std::span<config::Scenario>(&scenario, 1));
}
}  // namespace fbsched::nodes
