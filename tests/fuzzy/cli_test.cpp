// The `fbsched fuzzy-table` subcommand.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "fbsched/cli/fuzzy_table.hpp"
#include "fbsched/sched/fuzzy_table.hpp"
#include "fbsched/sched/policies.hpp"
#include "test_support.hpp"

namespace fbsched::fuzzy {
namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = cli::fuzzy_table_main(args, out, err);
  return {code, out.str(), err.str()};
}

bool contains(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

TEST(FuzzyTableCli, PrintsTheMatchCountAndEveryMismatchWithItsRawCentroid) {
  const CliRun r = run({test::shipped("paper.fll").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "matches: 167/169, mismatches: 2, largest difference: 1")) << r.out;
  EXPECT_TRUE(contains(r.out, "e= -1 ec=  5 paper=  0 generated= -1 raw=-0.538465")) << r.out;
  EXPECT_TRUE(contains(r.out, "e=  5 ec= -4 paper=  0 generated= -1 raw=-0.538465")) << r.out;
  EXPECT_TRUE(r.err.empty());
}

TEST(FuzzyTableCli, TheEarlierEvenDesignStillGives162) {
  const CliRun r = run({test::shipped("paper-even.fll").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "matches: 162/169, mismatches: 7, largest difference: 1")) << r.out;
  EXPECT_TRUE(contains(r.out, "e= -3 ec=  4 paper=  2 generated=  1 raw=+1.484852")) << r.out;
  EXPECT_TRUE(contains(r.out, "e=  4 ec= -6 paper=  2 generated=  1 raw=+1.484852")) << r.out;
}

TEST(FuzzyTableCli, WritesATableThatTheFfsPolicyCanLoad) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("fbsched-fuzzy-cli-test-" + std::to_string(::getpid()) + ".txt");
  const CliRun r = run({"paper", "--out", file.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  sched::PolicySpec spec;
  spec.table = file.string();
  EXPECT_EQ(sched::load_table(spec), test::expected_generated_table());
  std::filesystem::remove(file);
}

TEST(FuzzyTableCli, ComparesAgainstAnotherReferenceTable) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("fbsched-fuzzy-cli-ref-" + std::to_string(::getpid()) + ".txt");
  test::expected_generated_table().save(file);
  const CliRun r = run({"paper", "--reference", file.string()});
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.out, "matches: 169/169, mismatches: 0")) << r.out;
  std::filesystem::remove(file);
}

TEST(FuzzyTableCli, UsageErrorsExitWith2) {
  EXPECT_EQ(run({}).code, 2);
  EXPECT_EQ(run({"paper", "--out"}).code, 2);
  EXPECT_EQ(run({"paper", "--bogus"}).code, 2);
  EXPECT_EQ(run({"a.fll", "b.fll"}).code, 2);
  EXPECT_TRUE(contains(run({}).err, "DESIGN is required")) << run({}).err;
  // One line, naming the command.
  const CliRun bogus = run({"paper", "--bogus"});
  EXPECT_EQ(bogus.err.rfind("fbsched fuzzy-table: ", 0), 0u) << bogus.err;
  EXPECT_TRUE(contains(bogus.err, "--bogus")) << bogus.err;
  EXPECT_EQ(std::count(bogus.err.begin(), bogus.err.end(), '\n'), 1) << bogus.err;
}

TEST(FuzzyTableCli, TakesOptEqualsValue) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("fbsched-fuzzy-cli-eq-" + std::to_string(::getpid()) + ".txt");
  const CliRun r = run({"paper", "--out=" + file.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  sched::PolicySpec spec;
  spec.table = file.string();
  EXPECT_EQ(sched::load_table(spec), test::expected_generated_table());
  std::filesystem::remove(file);
}

TEST(FuzzyTableCli, HelpExitsWith0) {
  const CliRun r = run({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.out, "Usage: fbsched fuzzy-table [OPTIONS] DESIGN")) << r.out;
  EXPECT_TRUE(contains(r.out, "--reference FILE")) << r.out;
}

TEST(FuzzyTableCli, BadDesignExitsWith1AndNamesTheFile) {
  const std::string file = test::fixture("syntax-error.fll").string();
  const CliRun r = run({file});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "fbsched fuzzy-table: " + file + ": [import error]")) << r.err;
}

TEST(FuzzyTableCli, BadReferenceTableExitsWith1) {
  const CliRun r = run({"paper", "--reference", test::fixture("table-12-rows.txt").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "table has 12 rows, expected 13")) << r.err;
}

}  // namespace
}  // namespace fbsched::fuzzy
