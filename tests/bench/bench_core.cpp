// SPDX-License-Identifier: Apache-2.0
// In-process case study and virtual-CPU throughput.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "fbsched/config/scenario.hpp"
#include "fbsched/core/lti.hpp"
#include "fbsched/kernel/kernel.hpp"
#include "fbsched/nodes/composed.hpp"
#include "fbsched/nodes/policies.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/simulate.hpp"

namespace {

fbsched::config::Scenario paper(const std::string& policy) {
  auto sc = fbsched::config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                                           "deploy/scenarios/paper.yaml");
  sc.scheduler.policy.name = policy;
  sc.utilisation_noise = 0.1;
  return sc;
}

// The whole 4-s case study, in process: plant, executor, kernel, scheduler, metrics.
void BM_CaseStudy(benchmark::State& state, const char* policy, bool log_jobs) {
  const auto sc = paper(policy);
  const auto reg = fbsched::sched::PolicyRegistry::builtin();
  std::size_t events = 0;
  for (auto _ : state) {
    auto r = fbsched::sim::simulate(sc, reg, {log_jobs});
    events = r.jobs.size();
    benchmark::DoNotOptimize(r.summary.mean_error);
  }
  state.counters["job_events"] = static_cast<double>(events);
}
BENCHMARK_CAPTURE(BM_CaseStudy, ffs, "ffs", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CaseStudy, ffs_with_job_log, "ffs", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CaseStudy, ideal, "ideal", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CaseStudy, open, "open", false)->Unit(benchmark::kMillisecond);

// The same case study composed: the four component nodes on one runtime over
// the in-process transport (issue 9: within 1.5x of BM_CaseStudy/ffs). The
// logger keeps the result in memory; no file is written.
void BM_Composed(benchmark::State& state, const char* policy, bool log_jobs) {
  const auto sc = paper(policy);
  const auto reg = fbsched::nodes::policy_registry();
  std::size_t events = 0;
  for (auto _ : state) {
    auto r = fbsched::nodes::run_composed(sc, reg, {{}, log_jobs});
    if (!r.result) {
      state.SkipWithError("composed run did not complete");
      break;
    }
    events = r.result->jobs.size();
    benchmark::DoNotOptimize(r.result->summary.mean_error);
  }
  state.counters["job_events"] = static_cast<double>(events);
}
BENCHMARK_CAPTURE(BM_Composed, ffs, "ffs", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Composed, ffs_with_job_log, "ffs", true)->Unit(benchmark::kMillisecond);

// Kernel alone: hooks that only hand out execution times.
struct Fixed final : fbsched::kernel::Hooks {
  std::uint64_t n = 0;
  fbsched::kernel::Time on_arrival(std::size_t task, std::uint64_t,
                                   fbsched::kernel::Time) override {
    ++n;
    return 100'000 + static_cast<fbsched::kernel::Time>(task % 3) * 10'000;
  }
  void on_start(std::size_t, const fbsched::kernel::Job&, fbsched::kernel::Time) override { ++n; }
  void on_finish(std::size_t, const fbsched::kernel::Job&, fbsched::kernel::Time) override { ++n; }
};

// Events = arrivals + starts + finishes, counted by the hooks (the job log is
// off: its growth would measure the allocator, not the kernel).
void BM_KernelEvents(benchmark::State& state) {
  const auto tasks = static_cast<std::size_t>(state.range(0));
  std::vector<fbsched::kernel::TaskParams> params;
  for (std::size_t i = 0; i < tasks; ++i)
    params.push_back({"t" + std::to_string(i), static_cast<int>(i),
                      static_cast<fbsched::kernel::Time>(2'000'000 + 700'000 * i), 0});
  std::uint64_t events = 0;
  for (auto _ : state) {
    Fixed hooks;
    fbsched::kernel::Kernel k(params, fbsched::kernel::Scheduling::fixed_priority, hooks);
    k.run_until(1'000'000'000);  // 1 s of virtual time
    events += hooks.n;
    benchmark::DoNotOptimize(k.busy());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(events));
  state.counters["events_per_s"] =
      benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_KernelEvents)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);

// One exact ZOH step of the paper's plant: modal form against expm.
void BM_PlantAdvanceModal(benchmark::State& state) {
  fbsched::core::LtiPlant p(fbsched::core::from_transfer_function({1000}, {0.5, 1, 0}));
  p.set_input(1.0);
  double dt = 1e-3;
  for (auto _ : state) {
    p.advance(dt);
    dt = dt == 1e-3 ? 1.1e-3 : 1e-3;
  }
  benchmark::DoNotOptimize(p.output0());
}
BENCHMARK(BM_PlantAdvanceModal);

void BM_PlantZohExpm(benchmark::State& state) {
  const auto ss = fbsched::core::from_transfer_function({1000}, {0.5, 1, 0});
  for (auto _ : state) benchmark::DoNotOptimize(fbsched::core::zoh(ss, 1e-3));
}
BENCHMARK(BM_PlantZohExpm);

}  // namespace

BENCHMARK_MAIN();
