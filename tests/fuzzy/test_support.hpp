#pragma once
// Shared helpers for the fuzzy tests.

#include <cstdint>
#include <filesystem>
#include <string>

#include "fbsched/sched/fuzzy_table.hpp"
#include "fbsched/sched/policy.hpp"

namespace fbsched::fuzzy::test {

inline std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(FBSCHED_FUZZY_FIXTURES) / name;
}
inline std::filesystem::path shipped(const std::string& name) {
  return sched::data_dir() / "fuzzy" / name;
}

inline sched::Observation obs(double measured_utilisation, std::uint64_t seq = 0) {
  sched::Observation o;
  o.seq = seq;
  o.measured_utilisation = measured_utilisation;
  return o;
}

// The table the shipped design (data/fuzzy/paper.fll, output half-width 14/5)
// generates: the paper's Table 2 except at the 2 cells marked in the comments.
inline sched::LookupTable expected_generated_table() {
  using G = sched::LookupTable::Grid;
  const G grid{{
      {6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 5, 5, 5},
      {6, 6, 6, 6, 5, 5, 5, 4, 4, 4, 3, 3, 3},
      {6, 6, 6, 6, 5, 5, 5, 4, 3, 3, 2, 2, 2},
      {6, 6, 6, 6, 5, 5, 5, 4, 3, 2, 2, 1, 0},
      {5, 4, 4, 4, 3, 3, 3, 3, 2, 2, 1, 0, -1},
      {5, 4, 3, 3, 2, 2, 2, 2, 2, 1, 0, -1, -1},  // (-1, 5): paper 0
      {5, 4, 3, 2, 2, 1, 0, 0, 0, 0, -1, -1, -2},
      {4, 3, 2, 2, 2, 1, 0, -1, -1, -1, -2, -2, -3},
      {3, 2, 2, 1, 1, 1, 0, -1, -1, -1, -2, -3, -4},
      {2, 2, 1, 0, 0, 0, 0, -1, -1, -2, -3, -4, -5},
      {2, 1, 0, -1, -2, -2, -2, -2, -2, -3, -3, -4, -5},
      {1, 0, -1, -1, -2, -3, -3, -3, -3, -4, -4, -4, -5},  // (5, -4): paper 0
      {0, -1, -1, -2, -3, -4, -5, -5, -5, -6, -6, -6, -6},
  }};
  return sched::LookupTable(grid);
}

// The table the earlier design (data/fuzzy/paper-even.fll, output half-width
// 7/3) generates: the paper's Table 2 except at the 7 cells marked.
inline sched::LookupTable expected_even_table() {
  using G = sched::LookupTable::Grid;
  const G grid{{
      {6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 5, 5, 5},
      {6, 6, 6, 6, 5, 5, 5, 4, 4, 4, 3, 3, 3},
      {6, 6, 6, 6, 5, 5, 5, 4, 3, 3, 2, 2, 2},
      {6, 6, 6, 6, 5, 5, 5, 4, 3, 2, 1, 1, 0},   // (-3, 4): paper 2
      {5, 4, 4, 4, 3, 3, 3, 3, 2, 1, 1, 0, -1},  // (-2, 3): paper 2
      {5, 4, 3, 3, 2, 2, 2, 2, 2, 1, 0, 0, -1},
      {5, 4, 3, 2, 1, 1, 0, 0, 0, 0, -1, -1, -2},     // (0, -2): paper 2
      {4, 3, 2, 1, 1, 1, 0, -1, -1, -1, -2, -2, -3},  // (1, -3), (1, -2): paper 2
      {3, 2, 2, 1, 1, 1, 0, -1, -1, -1, -2, -3, -4},
      {2, 1, 1, 0, 0, 0, 0, -1, -1, -2, -3, -4, -5},      // (3, -5): paper 2
      {1, 1, 0, -1, -2, -2, -2, -2, -2, -3, -3, -4, -5},  // (4, -6): paper 2
      {1, 0, 0, -1, -2, -3, -3, -3, -3, -4, -4, -4, -5},
      {0, -1, -1, -2, -3, -4, -5, -5, -5, -6, -6, -6, -6},
  }};
  return sched::LookupTable(grid);
}

}  // namespace fbsched::fuzzy::test
