#include "fbsched/sched/fuzzy_table.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace fbsched::sched {

int quantise(double x, double gain, int levels) noexcept {
  const double v = gain * x;
  if (std::isnan(v)) return 0;
  if (v >= levels) return levels;
  if (v <= -levels) return -levels;
  return static_cast<int>(std::lround(v));
}

LookupTable LookupTable::load(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw TableError(file.string() + ": cannot open look-up table file");
  LookupTable t;
  std::string line;
  int lineno = 0;
  int row = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    for (char& c : line)
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    if (line.find_first_not_of(' ') == std::string::npos) continue;
    const std::string where = file.string() + ":" + std::to_string(lineno) + ": ";
    if (row >= kTableSize)
      throw TableError(where + "more than " + std::to_string(kTableSize) + " rows");
    std::istringstream cells(line);
    std::string cell;
    int col = 0;
    while (cells >> cell) {
      int q = 0;
      const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), q);
      if (ec != std::errc{} || ptr != cell.data() + cell.size())
        throw TableError(where + "'" + cell + "' is not an integer");
      if (q < -kOutputLevels || q > kOutputLevels)
        throw TableError(where + "entry " + std::to_string(q) + " outside -7..7");
      if (col >= kTableSize)
        throw TableError(where + "more than " + std::to_string(kTableSize) + " columns");
      t.set(row - kInputLevels, col - kInputLevels, q);
      ++col;
    }
    if (col != kTableSize)
      throw TableError(where + "row has " + std::to_string(col) + " columns, expected " +
                       std::to_string(kTableSize));
    ++row;
  }
  if (row != kTableSize)
    throw TableError(file.string() + ": table has " + std::to_string(row) + " rows, expected " +
                     std::to_string(kTableSize));
  return t;
}

LookupTable LookupTable::paper() {
  // Read once per process: every ffs policy (one per executor in a fleet) shares it.
  static const LookupTable table = load(data_dir() / "fuzzy" / "paper-table2.txt");
  return table;
}

void LookupTable::save(const std::filesystem::path& file, const std::string& comment) const {
  std::ofstream out(file);
  if (!out) throw TableError(file.string() + ": cannot write look-up table file");
  std::istringstream lines(comment);
  for (std::string l; std::getline(lines, l);) out << "# " << l << '\n';
  out << "# rows: quantised e = -6..6; columns: quantised ec = -6..6\n";
  for (const auto& r : grid_) {
    for (std::size_t c = 0; c < r.size(); ++c) {
      char buf[8];
      std::snprintf(buf, sizeof buf, c == 0 ? "%2d" : " %2d", static_cast<int>(r[c]));
      out << buf;
    }
    out << '\n';
  }
  if (!out) throw TableError(file.string() + ": write failed");
}

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("FBSCHED_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return FBSCHED_SOURCE_DATA_DIR;
}

}  // namespace fbsched::sched
