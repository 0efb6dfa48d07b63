// SPDX-License-Identifier: Apache-2.0
#pragma once
// Off-line compilation of a design into the 13x13 look-up table (paper §4, step 5).

#include <array>
#include <iosfwd>
#include <vector>

#include "fbsched/fuzzy/design.hpp"
#include "fbsched/sched/fuzzy_table.hpp"

namespace fbsched::fuzzy {

/// Raw centroids within this distance of a half-integer are read as the exact
/// tie. fuzzylite integrates the centroid by the midpoint rule, so a centroid
/// that is exactly 1/2 comes out as 0.4999998 (resolution 1000) or 0.4999936
/// (resolution 100); the nearest non-tie value of the paper design is 0.0147
/// away from a half-integer.
inline constexpr double kTieTolerance = 1e-3;

/// The documented rounding rule from raw centroid to quantised output:
/// round half up (ties go towards +inf, i.e. to the larger eta), after
/// snapping near-ties as above, then saturate to -7..7. NaN (no rule fired)
/// gives 0, i.e. eta = 1. Half up is what the paper's Table 2 does at its four
/// tie cells: +1/2 -> 1 at (e,ec) = (-2,4), (4,-5), and -1/2 -> 0 at (-1,5), (5,-4).
[[nodiscard]] int round_output(double raw) noexcept;

using RawGrid = std::array<std::array<double, sched::kTableSize>, sched::kTableSize>;

/// A table compiled from a design, with the raw centroid of every cell.
struct GeneratedTable {
  sched::LookupTable table;
  /// raw[qe + 6][qec + 6]: the unrounded centroid at the quantised point.
  RawGrid raw{};
  [[nodiscard]] double raw_at(int qe, int qec) const noexcept {
    return raw[static_cast<unsigned>(qe + sched::kInputLevels)]
              [static_cast<unsigned>(qec + sched::kInputLevels)];
  }
};

/// Evaluates the design at every quantised pair (qe, qec) in -6..6 and rounds.
[[nodiscard]] GeneratedTable generate_table(Design& design);

/// One cell where a generated table differs from a reference.
struct Mismatch {
  int qe = 0;
  int qec = 0;
  int reference = 0;
  int generated = 0;
  double raw = 0.0;
};

struct Comparison {
  int matches = 0;
  /// Row-major (qe, then qec) order.
  std::vector<Mismatch> mismatches;
  /// Largest |generated - reference| over all cells.
  int max_abs_diff = 0;
};

[[nodiscard]] Comparison compare(const GeneratedTable& generated,
                                 const sched::LookupTable& reference);

/// Prints the generated and reference tables side by side, then the match
/// count and every mismatching cell with its raw centroid.
void print_comparison(std::ostream& out, const GeneratedTable& generated,
                      const sched::LookupTable& reference, const Comparison& comparison);

}  // namespace fbsched::fuzzy
