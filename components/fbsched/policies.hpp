#pragma once
#include <string>
#include <vector>

#include "fbsched/sched/policy.hpp"

namespace fbsched::cli {
/// Every policy this build knows: the built-in ones plus the fuzzy library's.
[[nodiscard]] sched::PolicyRegistry policy_registry();
/// `fbsched fuzzy-table ...`; returns the exit code.
int fuzzy_table(const std::vector<std::string>& args);
}  // namespace fbsched::cli
