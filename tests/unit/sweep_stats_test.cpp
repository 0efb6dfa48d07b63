// SPDX-License-Identifier: Apache-2.0
// The sweep's statistics over seeds, on known inputs: quantiles (type 7),
// the tail of the mean error, misses and the utilisation error of a cell.
#include "fbsched/sim/sweep_stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fbsched/report/table.hpp"

using namespace fbsched::sim;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> one_to(int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  std::iota(v.begin(), v.end(), 1.0);
  return v;
}

Summary run(double mean_error, std::vector<double> u, std::vector<std::uint64_t> misses) {
  Summary s;
  s.mean_error = mean_error;
  s.actual_utilisation_per_second = std::move(u);
  const char* names[] = {"tau1", "tau2", "tau3"};
  for (std::size_t k = 0; k < misses.size(); ++k) {
    Summary::Task t;
    t.name = names[k];
    t.deadline_misses = misses[k];
    s.tasks.push_back(t);
  }
  return s;
}

}  // namespace

// 1..10, shuffled: h = q (n - 1) = 9q, so the median is 5.5 (h = 4.5),
// p95 is 9 + 0.55 = 9.55 (h = 8.55) and p99 is 9 + 0.91 = 9.91 (h = 8.91).
TEST(SweepStats, QuantilesOfOneToTenInterpolateBetweenOrderStatistics) {
  const std::vector<double> v{7, 3, 10, 1, 9, 5, 2, 8, 4, 6};

  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(quantile(v, 0.95), 9.55);
  EXPECT_DOUBLE_EQ(quantile(v, 0.99), 9.91);
  EXPECT_EQ(quantile(v, 0.0), 1.0);
  EXPECT_EQ(quantile(v, 1.0), 10.0);
  EXPECT_EQ(quantile(v, 1.0 / 9.0), 2.0);  // h = 1 exactly: an order statistic
}

TEST(SweepStats, TailOfOneToTenWithAThreshold) {
  const std::vector<double> v{7, 3, 10, 1, 9, 5, 2, 8, 4, 6};

  const Tail t = tail(v, 7.0);

  EXPECT_EQ(t.n, 10u);
  EXPECT_DOUBLE_EQ(t.mean, 5.5);
  EXPECT_DOUBLE_EQ(t.sd, std::sqrt(82.5 / 9.0));  // sum (i - 5.5)^2 = 82.5
  EXPECT_DOUBLE_EQ(t.median, 5.5);
  EXPECT_DOUBLE_EQ(t.p95, 9.55);
  EXPECT_DOUBLE_EQ(t.p99, 9.91);
  EXPECT_EQ(t.max, 10.0);
  EXPECT_EQ(t.above, 3u);  // 8, 9, 10: strictly above 7
  EXPECT_EQ(tail(v).above, 0u);
}

// The 1000-seed case: h = 999 q. Median between the 500th and 501st values,
// p95 at h = 949.05 (950 + 0.05), p99 at h = 989.01 (990 + 0.01).
TEST(SweepStats, TailOfAThousandRunsInReverseOrder) {
  auto v = one_to(1000);
  std::reverse(v.begin(), v.end());

  const Tail t = tail(v, 990.0);

  EXPECT_DOUBLE_EQ(t.mean, 500.5);
  EXPECT_DOUBLE_EQ(t.median, 500.5);
  EXPECT_NEAR(t.p95, 950.05, 1e-9);
  EXPECT_NEAR(t.p99, 990.01, 1e-9);
  EXPECT_EQ(t.max, 1000.0);
  EXPECT_EQ(t.above, 10u);
}

TEST(SweepStats, OneRunHasNoStandardDeviationAndNoRunsNothing) {
  const Tail one = tail({0.5}, 0.4);
  EXPECT_EQ(one.n, 1u);
  EXPECT_EQ(one.mean, 0.5);
  EXPECT_TRUE(std::isnan(one.sd));
  EXPECT_EQ(one.median, 0.5);
  EXPECT_EQ(one.p95, 0.5);
  EXPECT_EQ(one.p99, 0.5);
  EXPECT_EQ(one.max, 0.5);
  EXPECT_EQ(one.above, 1u);

  const Tail none = tail({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.median));
  EXPECT_TRUE(std::isnan(none.max));
}

// A diverged run (inf) or a broken one (NaN) sorts last and is never hidden.
TEST(SweepStats, NonFiniteRunsSortLastAndCountAsAbove) {
  const Tail inf = tail({1.0, kInf, 2.0}, 5.0);
  EXPECT_EQ(inf.median, 2.0);
  EXPECT_EQ(inf.p99, kInf);  // h = 1.98: between 2 and inf
  EXPECT_EQ(inf.max, kInf);
  EXPECT_EQ(inf.mean, kInf);
  EXPECT_EQ(inf.above, 1u);

  const Tail nan = tail({kNaN, 1.0, 2.0}, 5.0);
  EXPECT_EQ(nan.median, 2.0);
  EXPECT_TRUE(std::isnan(nan.p99));
  EXPECT_TRUE(std::isnan(nan.max));
  EXPECT_EQ(nan.above, 1u);

  EXPECT_EQ(quantile({kInf, kInf, 1.0}, 0.9), kInf);
  EXPECT_THROW((void)quantile({1.0}, 1.5), std::invalid_argument);
  EXPECT_THROW((void)quantile({1.0}, kNaN), std::invalid_argument);
}

// Two runs of one cell, U_R = 0.85:
//  run 1: U = 0.5, 0.85, 0.9, 0.8 -> |U - U_R| = 0.35, 0, 0.05, 0.05 -> mean 0.1125
//  run 2: U = 0.7, 0.87, 0.84, 0.85 -> 0.15, 0.02, 0.01, 0 -> mean 0.045
//  worst second after the first: 0.05 (run 1, seconds 2 and 3);
//  mean over runs per second: 0.6, 0.86, 0.87, 0.825 -> worst after 1 s: 0.025 (s = 3).
TEST(SweepStats, ACellsMissesAndUtilisationError) {
  SweepRow row{"ffs", 0.2, {}};
  row.runs.push_back(run(0.0005, {0.5, 0.85, 0.9, 0.8}, {10, 20, 0}));
  row.runs.push_back(run(0.0007, {0.7, 0.87, 0.84, 0.85}, {30, 25, 0}));

  const auto cells = sweep_stats({row}, 0.85, 0.0006);

  ASSERT_EQ(cells.size(), 1u);
  const auto& c = cells[0];
  EXPECT_EQ(c.policy, "ffs");
  EXPECT_EQ(c.noise, 0.2);
  EXPECT_EQ(c.error.n, 2u);
  EXPECT_DOUBLE_EQ(c.error.mean, 0.0006);
  EXPECT_EQ(c.error.max, 0.0007);
  EXPECT_EQ(c.error.above, 1u);
  EXPECT_EQ(c.task_names, (std::vector<std::string>{"tau1", "tau2", "tau3"}));
  EXPECT_EQ(c.misses_mean, (std::vector<double>{20.0, 22.5, 0.0}));
  EXPECT_EQ(c.misses_max, (std::vector<double>{30.0, 25.0, 0.0}));
  EXPECT_NEAR(c.u_error, (0.1125 + 0.045) / 2, 1e-15);
  EXPECT_NEAR(c.u_worst_after_1s, 0.05, 1e-15);
  EXPECT_NEAR(c.u_worst_mean_after_1s, 0.025, 1e-15);
}

TEST(SweepStats, TheTailTableIsInMillimetres) {
  SweepRow ffs{"ffs", 0.2, {}};
  for (double e : {0.0005, 0.0007}) ffs.runs.push_back(run(e, {0.85}, {0, 0, 0}));
  ffs.runs.back().verdict.mark(Verdict::Kind::degraded, 0.28, "a command rejected");
  SweepRow ideal{"ideal", 0.0, {}};
  ideal.runs.push_back(run(0.0005, {0.85}, {0, 0, 0}));
  const auto cells = sweep_stats({ideal, ffs}, 0.85, 0.0006);

  std::ostringstream os;
  print_tails(os, cells, 0.0006);

  EXPECT_EQ(os.str(),
            "tail of the mean tracking error over seeds [mm] (quantiles interpolated, type 7)\n"
            "policy      r       runs        mean          sd      median         p95         p99"
            "         max  degraded  > 0.6 mm\n"
            "ideal       -          1      0.5000           -      0.5000      0.5000      0.5000"
            "      0.5000         0  0\n"
            "ffs         0.20       2      0.6000      0.1414      0.6000      0.6900      0.6980"
            "      0.7000         1  1\n");
}

TEST(SweepStats, ADivergedRunPrintsDivergedNeverInf) {
  SweepRow row{"ffs", 0.1, {}};
  row.runs.push_back(run(0.0005, {0.85}, {0, 0, 0}));
  row.runs.push_back(run(kInf, {0.85}, {0, 0, 0}));
  std::ostringstream os;
  print_tails(os, sweep_stats({row}, 0.85), std::nullopt);
  const std::string line = os.str().substr(os.str().rfind("ffs"));
  EXPECT_EQ(line,
            "ffs         0.10       2    diverged           -    diverged    diverged    diverged"
            "    diverged         0\n");
}

// A run stopped by metrics.diverge_above has a finite mean over the time it
// reached and its verdict says diverged: it counts as infinite, and the
// utilisation statistics take only the seconds it reached.
//  run 1: U = 0.8, 0.9 -> |U - U_R| = 0.05, 0.05 -> mean 0.05
//  run 2 (diverged in second 1): U = 0.6, NaN -> 0.25 over its one second
//  u_error (0.05 + 0.25) / 2 = 0.15; worst after 1 s 0.05; per-second means
//  0.7 (2 runs), 0.9 (1 run) -> worst mean after 1 s 0.05.
TEST(SweepStats, AStoppedDivergedRunCountsAsInfiniteAndItsSecondsAsReached) {
  SweepRow row{"open", 0.0, {}};
  row.runs.push_back(run(0.0005, {0.8, 0.9}, {1, 2, 0}));
  Summary stopped = run(12.5, {0.6, kNaN}, {3, 4, 0});
  stopped.verdict.mark(Verdict::Kind::diverged, 1.2, "tracking error above the bound");
  row.runs.push_back(stopped);

  const auto cells = sweep_stats({row}, 0.85, 0.0006);

  ASSERT_EQ(cells.size(), 1u);
  const auto& c = cells[0];
  EXPECT_EQ(c.diverged, 1u);
  EXPECT_EQ(c.error.mean, kInf);
  EXPECT_EQ(c.error.max, kInf);
  EXPECT_EQ(c.error.median, kInf);  // h = 0.5: between 0.0005 and inf
  EXPECT_EQ(c.error.above, 1u);
  EXPECT_NEAR(c.u_error, 0.15, 1e-15);
  EXPECT_NEAR(c.u_worst_after_1s, 0.05, 1e-15);
  EXPECT_NEAR(c.u_worst_mean_after_1s, 0.05, 1e-15);
  EXPECT_EQ(c.misses_mean, (std::vector<double>{2.0, 3.0, 0.0}));

  std::ostringstream os;
  fbsched::report::print_sweep(os, "s", 2, {row});
  EXPECT_NE(os.str().find("diverged"), std::string::npos) << os.str();
  EXPECT_EQ(os.str().find("12500"), std::string::npos) << os.str();
}

TEST(SweepStats, TheStatsFileHasOneLinePerCell) {
  SweepRow row{"ffs", 0.1, {}};
  row.runs.push_back(run(0.0005, {0.5, 0.9}, {1, 2, 0}));
  row.runs.push_back(run(kInf, {0.7, 0.9}, {3, 4, 0}));
  const auto cells = sweep_stats({row}, 0.85, 0.0006);
  const auto file = std::filesystem::temp_directory_path() /
                    ("fbsched-stats-test-" +
                     std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + ".csv");

  fbsched::report::write_stats_csv(file, cells, 0.0006);

  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(file);
  EXPECT_EQ(text.str(),
            "policy,noise,runs,error_mean,error_sd,error_median,error_p95,error_p99,error_max,"
            "runs_above,threshold,misses_mean_tau1,misses_mean_tau2,misses_mean_tau3,"
            "misses_max_tau1,misses_max_tau2,misses_max_tau3,u_error,u_worst_after_1s,"
            "u_worst_mean_after_1s,runs_diverged,runs_degraded\n"
            "ffs,0.1,2,,,,,,,1,0.0006,2,3,0,3,4,0,0.15,0.05,0.05,1,0\n");  // non-finite: empty
}

TEST(SweepStats, AnUnwritableStatsFileIsAnErrorNamingIt) {
  const auto cells = sweep_stats({}, 0.85);
  try {
    fbsched::report::write_stats_csv("/proc/fbsched-no-such-dir/stats.csv", cells);
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/fbsched-no-such-dir"), std::string::npos)
        << e.what();
  }
}

// A run far off its track that no bound stopped: its figures take the
// exponent form, and every column keeps the width it has for a small run.
TEST(SweepTable, HugeValuesKeepTheirColumns) {
  Summary small = run(0.0005, {0.8, 0.9}, {1, 2, 0});
  small.error_per_second = {0.0004, 0.0006};
  Summary huge = run(2.5e6, {0.8, 0.9}, {123456789, 2, 0});
  huge.error_per_second = {1.5e6, 3.5e6};

  std::ostringstream os;
  fbsched::report::print_sweep(os, "s", 1,
                               {SweepRow{"ffs", 0.1, {small}}, SweepRow{"fcu", 0.1, {huge}}});

  std::vector<std::string> lines;
  std::istringstream in(os.str());
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_GE(lines.size(), 2u) << os.str();
  const std::string& a = lines[lines.size() - 2];
  const std::string& b = lines.back();
  EXPECT_EQ(a.size(), b.size()) << os.str();
  EXPECT_EQ(a,
            "ffs         0.10    0.5000 ± 0.0000    0.400    0.600      1.0     2.0     0.0     "
            "  0.800  0.900  ");
  EXPECT_EQ(b,
            "fcu         0.10  2.50e+09 ± 0.0000    1.50e+09 3.50e+09   1.2e+08 2.0     0.0     "
            "  0.800  0.900  ");
}
