// SPDX-License-Identifier: Apache-2.0
#pragma once
// `fbsched fuzzy-table DESIGN [--out FILE] [--csv DIR] [--reference FILE]`

#include <iosfwd>
#include <string>
#include <vector>

namespace fbsched::fuzzy {

/// Compiles DESIGN (.fll, .fis, or "paper" for the shipped design) into a
/// look-up table, prints it next to the reference table (default: the
/// paper's Table 2) with the match count and every mismatch's raw centroid,
/// and writes the table to --out in the format LookupTable::load reads.
/// --csv DIR also writes fuzzy-mf.csv and fuzzy-table.csv for tools/plot_fuzzy.py.
/// `args` excludes the program and subcommand names. Returns 0 on success,
/// 2 on a usage error, 1 on any other failure (message on `err`).
int fuzzy_table_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace fbsched::fuzzy
