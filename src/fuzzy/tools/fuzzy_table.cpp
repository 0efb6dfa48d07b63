// SPDX-License-Identifier: Apache-2.0
// fbsched-fuzzy-table: `fbsched fuzzy-table` as a program of its own.
#include "fbsched/cli/fuzzy_table.hpp"

#include <iostream>

int main(int argc, char** argv) {
  fbsched::component::Cli cli(
      "fbsched-fuzzy-table",
      "Compile a fuzzy design into the FFS look-up table and compare it (as fbsched fuzzy-table).");
  fbsched::cli::add_fuzzy_table(cli);
  return fbsched::component::run(cli, argc, argv,
                                 [&] { return fbsched::cli::fuzzy_table(cli, std::cout); });
}
