// SPDX-License-Identifier: Apache-2.0
#include "fbsched/cli/fuzzy_table.hpp"

#include <ostream>

#include "fbsched/fuzzy/cli.hpp"

namespace fbsched::cli {

void add_fuzzy_table(component::Cli& cli) {
  cli.positional("DESIGN", "fuzzy design: a .fll or .fis file, or 'paper' for the shipped one")
      .option("--out", "FILE", "write the generated look-up table (loadable as scheduler.table)")
      .option("--csv", "DIR", "write fuzzy-mf.csv and fuzzy-table.csv for tools/plot_fuzzy.py")
      .option("--reference", "FILE", "compare against this table instead of the paper's Table 2");
}

int fuzzy_table(const component::Cli& cli, std::ostream& out) {
  fuzzy::TableToolOptions o;
  o.design = *cli.get("DESIGN");
  o.out = cli.get("--out");
  o.csv = cli.get("--csv");
  o.reference = cli.get("--reference");
  fuzzy::table_tool(o, out);
  return component::kExitOk;
}

int fuzzy_table_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  component::Cli program("fbsched", "");
  auto sub = program.subcommand("fuzzy-table", "");
  add_fuzzy_table(sub);
  std::vector<std::string> argv{"fuzzy-table"};
  argv.insert(argv.end(), args.begin(), args.end());
  if (auto code = program.parse(argv, out, err)) return *code;
  try {
    return fuzzy_table(sub, out);
  } catch (const std::exception& e) {
    err << sub.name() << ": " << e.what() << '\n';
    return component::kExitFailed;
  }
}

}  // namespace fbsched::cli
