// SPDX-License-Identifier: Apache-2.0
#pragma once
// What `fbsched fuzzy-table DESIGN [--out FILE] [--csv DIR] [--reference FILE]`
// does, without its command line (components/fbsched parses that).

#include <iosfwd>
#include <optional>
#include <string>

namespace fbsched::fuzzy {

struct TableToolOptions {
  /// A .fll or .fis file, or "paper" for the shipped design.
  std::string design;
  /// Write the generated table here, in the format LookupTable::load reads.
  std::optional<std::string> out;
  /// Write fuzzy-mf.csv and fuzzy-table.csv here, for tools/plot_fuzzy.py.
  std::optional<std::string> csv;
  /// Compare against this table instead of the paper's Table 2.
  std::optional<std::string> reference;
};

/// Compiles the design into a look-up table and prints it on `out` next to
/// the reference table with the match count and every mismatch's raw
/// centroid; writes --out and --csv. Throws on any failure.
void table_tool(const TableToolOptions& options, std::ostream& out);

}  // namespace fbsched::fuzzy
