// Standalone `fbsched fuzzy-table`, until the fbsched executable dispatches to it.
#include <iostream>
#include <string>
#include <vector>

#include "fbsched/fuzzy/cli.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return fbsched::fuzzy::fuzzy_table_main(args, std::cout, std::cerr);
}
