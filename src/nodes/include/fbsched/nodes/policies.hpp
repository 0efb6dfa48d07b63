// SPDX-License-Identifier: Apache-2.0
#pragma once
#include "fbsched/sched/policy.hpp"

namespace fbsched::nodes {
/// Every policy this build knows: the built-in ones plus the fuzzy library's.
[[nodiscard]] sched::PolicyRegistry policy_registry();
}  // namespace fbsched::nodes
