// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>
#include <vector>

namespace fbsched::cli {
/// `fbsched fuzzy-table ...`; returns the exit code.
int fuzzy_table(const std::vector<std::string>& args);
}  // namespace fbsched::cli
