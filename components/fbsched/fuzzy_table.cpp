// SPDX-License-Identifier: Apache-2.0
#include "fuzzy_table.hpp"

#include <iostream>

#include "fbsched/fuzzy/cli.hpp"

namespace fbsched::cli {
int fuzzy_table(const std::vector<std::string>& args) {
  return fuzzy::fuzzy_table_main(args, std::cout, std::cerr);
}
}  // namespace fbsched::cli
