// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>
#include <string_view>

#include "fbsched/sched/policy.hpp"

namespace fbsched::nodes {
/// Every policy this build knows: the built-in ones plus the fuzzy library's.
[[nodiscard]] sched::PolicyRegistry policy_registry();
/// One line about a policy of policy_registry(); empty for a name it does not describe.
[[nodiscard]] std::string policy_description(std::string_view name);
}  // namespace fbsched::nodes
