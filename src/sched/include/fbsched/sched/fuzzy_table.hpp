// SPDX-License-Identifier: Apache-2.0
#pragma once
// The fuzzy scheduler's run-time half: quantisation and the 13x13 look-up table.

#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace fbsched::sched {

/// Number of quantisation levels on each side of zero for e and ec (-6..6).
inline constexpr int kInputLevels = 6;
/// Output levels (-7..7).
inline constexpr int kOutputLevels = 7;
inline constexpr int kTableSize = 2 * kInputLevels + 1;

/// Quantises x to round(gain * x), saturated to [-levels, levels].
/// Rounding is half away from zero (std::lround), so quantisation is odd:
/// q(-x) = -q(x). With gain 20, e = +-0.025 quantises to +-1 and
/// |e| >= 0.3 saturates at +-6. NaN quantises to 0.
[[nodiscard]] int quantise(double x, double gain, int levels) noexcept;

/// Thrown by LookupTable::load with the file and line of the problem.
class TableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Quantised output q(e, ec) for quantised inputs e, ec in -6..6.
class LookupTable {
 public:
  using Grid = std::array<std::array<std::int8_t, kTableSize>, kTableSize>;

  LookupTable() = default;
  explicit LookupTable(const Grid& grid) : grid_(grid) {}

  /// Reads a table file: 13 non-comment lines ('#' starts a comment) of 13
  /// integers in -7..7, separated by spaces or commas; rows are e = -6..6,
  /// columns ec = -6..6. Throws TableError naming the file and line.
  static LookupTable load(const std::filesystem::path& file);
  /// The paper's Table 2, compiled in from data/fuzzy/paper-table2.txt (no file is read).
  static LookupTable paper();
  /// Writes the format that load() reads, with a comment header.
  void save(const std::filesystem::path& file, const std::string& comment = {}) const;

  /// q for quantised inputs; arguments must lie in -6..6.
  [[nodiscard]] int at(int qe, int qec) const noexcept {
    return grid_[static_cast<unsigned>(qe + kInputLevels)]
                [static_cast<unsigned>(qec + kInputLevels)];
  }
  void set(int qe, int qec, int q) noexcept {
    grid_[static_cast<unsigned>(qe + kInputLevels)][static_cast<unsigned>(qec + kInputLevels)] =
        static_cast<std::int8_t>(q);
  }
  [[nodiscard]] const Grid& grid() const noexcept { return grid_; }
  friend bool operator==(const LookupTable&, const LookupTable&) = default;

 private:
  Grid grid_{};
};

/// Where fbsched's shipped data lives: $FBSCHED_DATA_DIR, else share/fbsched/data
/// beside the running program's bin/ directory (in the build tree, a link to data/).
[[nodiscard]] std::filesystem::path data_dir();

}  // namespace fbsched::sched
