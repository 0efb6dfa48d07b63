// SPDX-License-Identifier: Apache-2.0
// Crash-safe outputs (issue 11, point 1): the logger streams the trace files
// as the run goes, so a run that ends early leaves valid CSV up to where it
// got, and a summary.json that says it is incomplete, why, and how far it got.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fbsched/wire/wire.hpp"
#include "lockstep.hpp"

namespace {

using namespace fbsched;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

struct TempOut {
  TempOut() {
    path = fs::temp_directory_path() /
           ("fbsched-partial-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
  }
  ~TempOut() { fs::remove_all(path); }
  fs::path path;
};

// A scheduler that answers every report, and fails the run at report `fail_at`.
test::ScriptedScheduler failing_at(std::uint64_t fail_at) {
  return test::ScriptedScheduler([fail_at](const msg::UtilisationReport& r) {
    if (wire::from_wire_seq(r.seq).value_or(0) >= fail_at)
      throw std::runtime_error("scripted failure at report " + std::to_string(fail_at));
    return std::vector{test::answer(r, test::kAnswer)};
  });
}

TEST(PartialOutputs, ARunThatFailsHalfWayLeavesItsTracesAndAnIncompleteSummary) {
  TempOut out;
  nodes::LoggerOptions lo;
  lo.out = out.path;
  test::Lockstep run(88, test::ffs_paper(), {}, lo);
  auto scheduler = failing_at(100);  // t = 2.0 s
  const auto report = run.run(&scheduler);
  EXPECT_TRUE(report.any_failed());

  const auto summary = nlohmann::json::parse(slurp(out.path / "summary.json"));
  EXPECT_EQ(summary["complete"], false);
  // The scheduler failed, which aborted the logger's runtime: the logger was stopped.
  EXPECT_EQ(summary["incomplete"]["reason"], "stopped before the run ended");
  const double reached = summary["incomplete"]["reached"];
  // Every trace is on disk up to where all of them had got: the plant sends its grid in
  // blocks (256 points), so up to one block before the failure at t = 2 s.
  EXPECT_GE(reached, 2.0 - 0.257);
  EXPECT_LE(reached, 2.0);
  EXPECT_EQ(summary["verdict"]["reached"], reached);
  // Invocations 0..99 were answered: the trace holds them, in order.
  const std::string sched = slurp(out.path / "scheduler.csv");
  EXPECT_EQ(lines(sched), 1u + 100u) << sched.substr(sched.size() - 200);
  for (const char* f : {"trajectory.csv", "scheduler.csv", "periods.csv", "utilisation.csv",
                        "jobs.csv", "events.csv"}) {
    const std::string text = slurp(out.path / f);
    ASSERT_FALSE(text.empty()) << f;
    EXPECT_EQ(text.back(), '\n') << f << ": a torn last line";
  }
  // The grid up to `reached` (1 ms points), and no further than the plant got.
  const std::size_t grid = lines(slurp(out.path / "trajectory.csv")) - 1;
  EXPECT_GE(static_cast<double>(grid) + 1e-6, reached * 1000.0);
  EXPECT_LE(grid, 2100u);
  // summary.json is always whole: no leftover of the atomic replace.
  EXPECT_FALSE(fs::exists(out.path / "summary.json.part"));
}

TEST(PartialOutputs, ACompleteRunReplacesTheIncompleteSummary) {
  TempOut out;
  nodes::LoggerOptions lo;
  lo.out = out.path;
  test::Lockstep run(89, test::ffs_paper(1.0), {}, lo);
  auto scheduler = failing_at(1000);  // never
  const auto report = run.run(&scheduler);
  EXPECT_FALSE(report.any_failed());
  const auto summary = nlohmann::json::parse(slurp(out.path / "summary.json"));
  EXPECT_EQ(summary["complete"], true);
  EXPECT_FALSE(summary.contains("incomplete"));
  EXPECT_EQ(lines(slurp(out.path / "trajectory.csv")), 1u + 1000u);
  EXPECT_EQ(lines(slurp(out.path / "scheduler.csv")), 1u + 50u);
}

}  // namespace
