// SPDX-License-Identifier: Apache-2.0
#pragma once
// The command line of `fbsched fuzzy-table` (and of fbsched-fuzzy-table).
#include <iosfwd>
#include <string>
#include <vector>

#include "fbsched/component/cli.hpp"

namespace fbsched::cli {

/// Declares fuzzy-table's arguments (DESIGN, --out, --csv, --reference) on `cli`.
void add_fuzzy_table(component::Cli& cli);
/// Runs it with the parsed arguments (fuzzy::table_tool), printing on `out`. Throws on failure.
int fuzzy_table(const component::Cli& cli, std::ostream& out);
/// The whole `fbsched fuzzy-table ARGS...` (`args` without the program and
/// subcommand names), printing on `out` and `err`. Returns the exit code:
/// 0, 1 failed, 2 usage.
int fuzzy_table_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace fbsched::cli
