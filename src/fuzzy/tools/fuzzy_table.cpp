// SPDX-License-Identifier: Apache-2.0
// Standalone `fbsched fuzzy-table`, until the fbsched executable dispatches to it.
#include <iostream>
#include <string>
#include <vector>

#include "fbsched/fuzzy/cli.hpp"
#include "fbsched/version.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 1 && args[0] == "--version") {
    std::cout << fbsched::version_text("fbsched-fuzzy-table");
    return 0;
  }
  return fbsched::fuzzy::fuzzy_table_main(args, std::cout, std::cerr);
}
