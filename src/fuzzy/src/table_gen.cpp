// SPDX-License-Identifier: Apache-2.0
#include "fbsched/fuzzy/table_gen.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <string>

namespace fbsched::fuzzy {

int round_output(double raw) noexcept {
  if (std::isnan(raw)) return 0;
  if (const double tie = std::floor(raw) + 0.5; std::abs(raw - tie) < kTieTolerance) raw = tie;
  const double q = std::floor(raw + 0.5);
  if (q >= sched::kOutputLevels) return sched::kOutputLevels;
  if (q <= -sched::kOutputLevels) return -sched::kOutputLevels;
  return static_cast<int>(q);
}

GeneratedTable generate_table(Design& design) {
  GeneratedTable g;
  for (int qe = -sched::kInputLevels; qe <= sched::kInputLevels; ++qe)
    for (int qec = -sched::kInputLevels; qec <= sched::kInputLevels; ++qec) {
      const double raw = design.evaluate(qe, qec);
      g.raw[static_cast<unsigned>(qe + sched::kInputLevels)]
           [static_cast<unsigned>(qec + sched::kInputLevels)] = raw;
      g.table.set(qe, qec, round_output(raw));
    }
  return g;
}

Comparison compare(const GeneratedTable& generated, const sched::LookupTable& reference) {
  Comparison c;
  for (int qe = -sched::kInputLevels; qe <= sched::kInputLevels; ++qe)
    for (int qec = -sched::kInputLevels; qec <= sched::kInputLevels; ++qec) {
      const int g = generated.table.at(qe, qec);
      const int r = reference.at(qe, qec);
      if (g == r) {
        ++c.matches;
        continue;
      }
      c.mismatches.push_back({qe, qec, r, g, generated.raw_at(qe, qec)});
      c.max_abs_diff = std::max(c.max_abs_diff, std::abs(g - r));
    }
  return c;
}

void print_comparison(std::ostream& out, const GeneratedTable& generated,
                      const sched::LookupTable& reference, const Comparison& comparison) {
  char buf[64];
  out << "generated (rows e, columns ec; * = differs)";
  out << std::string(4 * sched::kTableSize + 6 - 43, ' ') << "reference\n";
  out << "e\\ec|";
  for (int qec = -sched::kInputLevels; qec <= sched::kInputLevels; ++qec) {
    std::snprintf(buf, sizeof buf, "%3d ", qec);
    out << buf;
  }
  out << " |";
  for (int qec = -sched::kInputLevels; qec <= sched::kInputLevels; ++qec) {
    std::snprintf(buf, sizeof buf, "%3d", qec);
    out << buf;
  }
  out << '\n';
  for (int qe = -sched::kInputLevels; qe <= sched::kInputLevels; ++qe) {
    std::snprintf(buf, sizeof buf, "%3d |", qe);
    out << buf;
    for (int qec = -sched::kInputLevels; qec <= sched::kInputLevels; ++qec) {
      // A '*' marks a cell that differs from the paper.
      const bool differs = generated.table.at(qe, qec) != reference.at(qe, qec);
      std::snprintf(buf, sizeof buf, "%3d%c", generated.table.at(qe, qec), differs ? '*' : ' ');
      out << buf;
    }
    out << " |";
    for (int qec = -sched::kInputLevels; qec <= sched::kInputLevels; ++qec) {
      std::snprintf(buf, sizeof buf, "%3d", reference.at(qe, qec));
      out << buf;
    }
    out << '\n';
  }
  const int cells = sched::kTableSize * sched::kTableSize;
  out << "matches: " << comparison.matches << "/" << cells
      << ", mismatches: " << comparison.mismatches.size()
      << ", largest difference: " << comparison.max_abs_diff << '\n';
  for (const auto& m : comparison.mismatches) {
    std::snprintf(buf, sizeof buf, "  e=%3d ec=%3d paper=%3d generated=%3d raw=%+.6f\n", m.qe,
                  m.qec, m.reference, m.generated, m.raw);
    out << buf;
  }
}

}  // namespace fbsched::fuzzy
