// SPDX-License-Identifier: Apache-2.0
// Cost of one fuzzy scheduler decision: table look-up (ffs) against online
// Mamdani inference through fuzzylite (ffs-online), in the same binary and run.
//
// Each iteration is one FS invocation on the next utilisation of a fixed
// pseudo-random sequence, so e and ec wander over the whole table instead of
// hitting one cached cell.

#include <benchmark/benchmark.h>

#include <array>
#include <random>
#include <vector>

#include "fbsched/fuzzy/design.hpp"
#include "fbsched/fuzzy/online_policy.hpp"
#include "fbsched/fuzzy/table_gen.hpp"
#include "fbsched/sched/policies.hpp"

namespace {

using namespace fbsched;

const std::vector<double>& utilisations() {
  static const std::vector<double> u = [] {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> d(0.85, 0.1);
    std::vector<double> v(4096);
    for (double& x : v) x = std::clamp(d(rng), 0.0, 1.0);
    return v;
  }();
  return u;
}

sched::PolicySpec spec() {
  sched::PolicySpec s;
  s.h_max = {0.007, 0.007};
  return s;
}

template <class P>
void run_decisions(benchmark::State& state, P& policy) {
  const auto& u = utilisations();
  std::array<double, 2> h{0.003, 0.004};
  std::array<double, 2> next{};
  sched::Observation obs;
  obs.periods = h;
  std::size_t i = 0;
  for (auto _ : state) {
    obs.measured_utilisation = u[i++ & (u.size() - 1)];
    policy.decide(obs, next);
    benchmark::DoNotOptimize(next.data());
    benchmark::ClobberMemory();
  }
}

template <class P>
void run_rescale(benchmark::State& state, P& policy) {
  const auto& u = utilisations();
  sched::Observation obs;
  std::size_t i = 0;
  for (auto _ : state) {
    obs.measured_utilisation = u[i++ & (u.size() - 1)];
    double eta = policy.rescale(obs);
    benchmark::DoNotOptimize(eta);
  }
}

sched::LookupTable generated() {
  fuzzy::Design d = fuzzy::Design::paper();
  return fuzzy::generate_table(d).table;
}

void BM_FfsTable_Rescale(benchmark::State& state) {
  sched::FuzzyTablePolicy p(spec(), generated());
  run_rescale(state, p);
}
void BM_FfsTable_Decide(benchmark::State& state) {
  sched::FuzzyTablePolicy p(spec(), generated());
  run_decisions(state, p);
}
void BM_FfsOnline_Rescale(benchmark::State& state) {
  fuzzy::FuzzyOnlinePolicy p(spec(), fuzzy::Design::paper());
  run_rescale(state, p);
}
void BM_FfsOnline_Decide(benchmark::State& state) {
  fuzzy::FuzzyOnlinePolicy p(spec(), fuzzy::Design::paper());
  run_decisions(state, p);
}
// Same inference on quantised inputs, rounded: the table's decisions at the
// inference's cost.
void BM_FfsOnlineQuantised_Decide(benchmark::State& state) {
  fuzzy::FuzzyOnlinePolicy p(spec(), fuzzy::Design::paper(), fuzzy::OnlineInputs::quantised);
  run_decisions(state, p);
}

// The MATLAB file of the same design: fuzzylite's FIS importer integrates the
// centroid over 100 points instead of the FLL's 1000.
void BM_FfsOnlineFisResolution100_Decide(benchmark::State& state) {
  fuzzy::FuzzyOnlinePolicy p(spec(),
                             fuzzy::Design::load(sched::data_dir() / "fuzzy" / "paper.fis"));
  run_decisions(state, p);
}

BENCHMARK(BM_FfsTable_Rescale);
BENCHMARK(BM_FfsTable_Decide);
BENCHMARK(BM_FfsOnline_Rescale);
BENCHMARK(BM_FfsOnline_Decide);
BENCHMARK(BM_FfsOnlineQuantised_Decide);
BENCHMARK(BM_FfsOnlineFisResolution100_Decide);

}  // namespace

BENCHMARK_MAIN();
