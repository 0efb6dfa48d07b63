// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/policies.hpp"

#include "fbsched/fuzzy/online_policy.hpp"
#include "fbsched/sched/policies.hpp"

namespace fbsched::nodes {
sched::PolicyRegistry policy_registry() {
  auto reg = sched::PolicyRegistry::builtin();
  fuzzy::register_policies(reg);
  return reg;
}
}  // namespace fbsched::nodes
