// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/policies.hpp"

#include <map>

#include "fbsched/fuzzy/online_policy.hpp"
#include "fbsched/sched/policies.hpp"

namespace fbsched::nodes {
sched::PolicyRegistry policy_registry() {
  auto reg = sched::PolicyRegistry::builtin();
  fuzzy::register_policies(reg);
  return reg;
}

std::string policy_description(std::string_view name) {
  // One line per policy of policy_registry() (shown by `fbsched policies`).
  static const std::map<std::string, std::string, std::less<>> kDescriptions{
      {"open", "open loop: no feedback scheduler, the periods stay as designed"},
      {"ideal", "ideal rescaling to U_R from the true execution times (paper eq. 4)"},
      {"ffs", "fuzzy feedback scheduler, look-up table (paper Table 2; scheduler.table)"},
      {"ffs-online", "fuzzy feedback scheduler, Mamdani inference at every invocation (fuzzylite)"},
  };
  const auto it = kDescriptions.find(name);
  return it == kDescriptions.end() ? std::string() : it->second;
}
}  // namespace fbsched::nodes
