// SPDX-License-Identifier: Apache-2.0
// The output writers (docs/outputs.md): RFC 4180 quoting, the one missing
// value, valid UTF-8, and checked writes.
#include "fbsched/report/outputs.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "fbsched/config/scenario.hpp"
#include "fbsched/report/csv.hpp"
#include "fbsched/report/file.hpp"
#include "fbsched/report/table.hpp"
#include "fbsched/report/trace_files.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using fbsched::report::csv_field;
using fbsched::report::csv_number;
using fbsched::report::valid_utf8;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `word` as a word of its own ("nan", not the one in "unanswered"), case-insensitive.
bool has_word(const std::string& text, const std::string& word) {
  std::string t;
  for (const char c : text) t += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (auto at = t.find(word); at != std::string::npos; at = t.find(word, at + 1)) {
    const bool left = at == 0 || !std::isalpha(static_cast<unsigned char>(t[at - 1]));
    const auto end = at + word.size();
    const bool right = end == t.size() || !std::isalpha(static_cast<unsigned char>(t[end]));
    if (left && right) return true;
  }
  return false;
}

fs::path temp_dir(const char* name) {
  return fs::temp_directory_path() / (std::string(name) + "-" + std::to_string(::getpid()));
}

TEST(CsvField, PlainTextIsWrittenAsIs) {
  EXPECT_EQ(csv_field("tau1"), "tau1");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("h_x y"), "h_x y");
}

TEST(CsvField, CommaQuoteAndLineBreaksAreQuotedAsRfc4180Says) {
  EXPECT_EQ(csv_field("tau,1"), "\"tau,1\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("a\nb"), "\"a\nb\"");
  EXPECT_EQ(csv_field("a\r\nb"), "\"a\r\nb\"");
}

TEST(CsvField, OtherControlCharactersAreQuotedToo) {
  EXPECT_EQ(csv_field("a\tb"), "\"a\tb\"");
  EXPECT_EQ(csv_field(std::string("a\0b", 3)), std::string("\"a\0b\"", 5));
}

TEST(CsvNumber, NonFiniteNumbersAreTheMissingValue) {
  EXPECT_EQ(csv_number(kNan), "");
  EXPECT_EQ(csv_number(kInf), "");
  EXPECT_EQ(csv_number(-kInf), "");
  EXPECT_EQ(csv_number(0.0), "0");
  EXPECT_EQ(csv_number(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(csv_number(-2.5e-12), "-2.5e-12");
}

TEST(ValidUtf8, KeepsValidTextAndReplacesEachInvalidSequence) {
  EXPECT_EQ(valid_utf8("plain"), "plain");
  EXPECT_EQ(valid_utf8("\xC3\xA9t\xC3\xA9"), "\xC3\xA9t\xC3\xA9");  // été
  EXPECT_EQ(valid_utf8("\xF0\x9F\x99\x82"), "\xF0\x9F\x99\x82");    // U+1F642
  EXPECT_EQ(valid_utf8("a\xFF"
                       "b"),
            "a\xEF\xBF\xBD"
            "b");                                   // never valid
  EXPECT_EQ(valid_utf8("a\xC3"), "a\xEF\xBF\xBD");  // cut short
  EXPECT_EQ(valid_utf8("\xE2\x82"
                       "x"),
            "\xEF\xBF\xBD"
            "x");                                                                 // one per prefix
  EXPECT_EQ(valid_utf8("\xC0\xAF"), "\xEF\xBF\xBD\xEF\xBF\xBD");                  // overlong
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // surrogate
}

TEST(CsvWriter, WritesRecordsWithTheMissingValue) {
  const fs::path dir = temp_dir("fbsched-csv");
  fs::create_directories(dir);
  fbsched::report::CsvWriter c(dir / "a.csv");
  c.text("t").text("tau,1").end();
  c.number(0.5).number(kNan).end();
  c.missing().integer(std::uint64_t{7}).end();
  c.close();
  EXPECT_EQ(read(dir / "a.csv"), "t,\"tau,1\"\n0.5,\n,7\n");
  fs::remove_all(dir);
}

TEST(OutputFile, AFullDiskIsAnErrorNamingTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  try {
    fbsched::report::OutputFile f("/dev/full");
    f.write("some bytes\n");
    f.close();
    FAIL() << "no error";
  } catch (const fbsched::report::OutputError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/full: cannot write: No space left on device");
    EXPECT_EQ(e.file(), fs::path("/dev/full"));
  }
}

TEST(OutputFile, AMissingDirectoryIsAnErrorNamingTheFile) {
  try {
    fbsched::report::write_file("/nonexistent-fbsched-dir/x.csv", "x");
    FAIL() << "no error";
  } catch (const fbsched::report::OutputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent-fbsched-dir/x.csv: cannot create: No such file or directory");
  }
}

fbsched::sim::RunResult paper_run() {
  auto sc =
      fbsched::config::load_scenario(fs::path(FBSCHED_SOURCE_DIR) / "deploy/scenarios/paper.yaml");
  sc.duration = 0.5;
  return fbsched::sim::simulate(sc, fbsched::sched::PolicyRegistry::builtin(), {false});
}

TEST(WriteOutputs, EachFileThatCannotBeWrittenIsNamed) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const auto r = paper_run();
  const fs::path dir = temp_dir("fbsched-full");
  for (const char* f : {"trajectory.csv", "scheduler.csv", "periods.csv", "utilisation.csv",
                        "jobs.csv", "summary.json"}) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    // This one file is on a full disk (summary.json is written beside it, then renamed).
    const std::string name = f;
    fs::create_symlink("/dev/full", dir / (name == "summary.json" ? "summary.json.part" : name));
    try {
      fbsched::report::write_outputs(r, dir);
      ADD_FAILURE() << f << ": no error";
    } catch (const fbsched::report::OutputError& e) {
      EXPECT_EQ(std::string(e.what()),
                (dir / f).string() + ": cannot write: No space left on device");
    }
  }
  fs::remove_all(dir);
}

TEST(SummaryDocument, ProvenanceIsTheLastMemberAndTheOnlyOneThatDiffers) {
  const auto r = paper_run();
  fbsched::report::RunContext a, b;
  b.program = "fbsched-logger";
  b.execution = "distributed";
  b.vendor = "cyclonedds";
  b.domain = 7;
  b.started -= std::chrono::hours(1);
  const std::string ja = fbsched::report::summary_document(r, a);
  const std::string jb = fbsched::report::summary_document(r, b);
  EXPECT_NE(ja, jb);
  EXPECT_EQ(fbsched::report::comparable_summary(ja), fbsched::report::comparable_summary(jb));
  const auto cut = fbsched::report::comparable_summary(ja);
  EXPECT_LT(cut.size(), ja.size());
  EXPECT_EQ(ja.substr(cut.size(), 17), "  \"provenance\": {");
  // After the provenance object only the document's closing brace follows.
  EXPECT_EQ(ja.substr(ja.size() - 6), "  }\n}\n");
  EXPECT_EQ(ja.substr(0, 25), "{\n  \"schema_version\": 2,\n");
}

TEST(SummaryDocument, ADivergedRunHasNullsAndTheFlag) {
  auto r = paper_run();
  r.summary.mean_error = kNan;
  r.summary.max_error = kInf;
  r.summary.error_per_second[0] = kInf;
  const std::string j = fbsched::report::summary_json(r.summary);
  EXPECT_NE(j.find("\"diverged\": true"), std::string::npos);
  EXPECT_NE(j.find("\"mean\": null"), std::string::npos);
  EXPECT_NE(j.find("\"max\": null"), std::string::npos);
  EXPECT_FALSE(has_word(j, "nan"));
  EXPECT_FALSE(has_word(j, "inf"));
  std::ostringstream table;
  fbsched::report::print_run(table, r.summary);
  EXPECT_NE(table.str().find("diverged"), std::string::npos) << table.str();
  EXPECT_FALSE(has_word(table.str(), "nan")) << table.str();
  EXPECT_FALSE(has_word(table.str(), "inf")) << table.str();
}

TEST(SummaryDocument, ControlCharactersAndInvalidUtf8StayValidJson) {
  auto r = paper_run();
  r.summary.scenario = "a\tb\x01\xFF";
  const std::string j = fbsched::report::summary_json(r.summary);
  EXPECT_NE(j.find(R"("scenario": "a\tb\u0001)"
                   "\xEF\xBF\xBD\""),
            std::string::npos)
      << j;
}

TEST(ReadSummary, ReadsBackWhatWasWritten) {
  auto r = paper_run();
  r.summary.scenario = "tab\there";
  r.summary.mean_error = kNan;
  const fs::path dir = temp_dir("fbsched-readback");
  fbsched::report::write_outputs(r, dir);
  const auto s = fbsched::report::read_summary(dir / "summary.json");
  EXPECT_EQ(s.scenario, "tab\there");
  EXPECT_TRUE(std::isnan(s.mean_error));
  EXPECT_EQ(s.max_error, r.summary.max_error);
  EXPECT_EQ(s.tasks.size(), r.summary.tasks.size());
  EXPECT_EQ(fbsched::report::summary_json(s), fbsched::report::summary_json(r.summary));
  fs::remove_all(dir);
}

}  // namespace

namespace {

// The same files, byte for byte: fbsched simulate streams them (simulate_streamed into
// TraceFileSink) and the logger rebuilds the whole run (write_outputs).
void expect_streamed_equals_whole(const fbsched::config::Scenario& sc, const char* name) {
  const auto& reg = fbsched::sched::PolicyRegistry::builtin();
  const fs::path whole = temp_dir((std::string(name) + "-whole").c_str());
  const fs::path streamed = temp_dir((std::string(name) + "-streamed").c_str());
  fs::remove_all(whole);
  fs::remove_all(streamed);
  const auto r = fbsched::sim::simulate(sc, reg, {true});
  const fbsched::report::RunContext context;
  fbsched::report::write_outputs(r, whole, context);
  fbsched::report::TraceFileSink sink(streamed);
  const auto s = fbsched::sim::simulate_streamed(sc, reg, sink, {true});
  sink.close();
  fbsched::report::write_summary(streamed, fbsched::report::summary_document(s, context));
  EXPECT_TRUE(s.grid_t.empty() && s.jobs.empty());  // the traces went to the files only
  for (const char* f :
       {"trajectory.csv", "scheduler.csv", "periods.csv", "utilisation.csv", "jobs.csv"}) {
    const std::string a = read(whole / f), b = read(streamed / f);
    EXPECT_GT(a.size(), 20u) << f;
    EXPECT_TRUE(a == b) << name << ": " << f << " differs (" << a.size() << " vs " << b.size()
                        << " bytes)";
  }
  EXPECT_EQ(fbsched::report::comparable_summary(read(whole / "summary.json")),
            fbsched::report::comparable_summary(read(streamed / "summary.json")));
  fs::remove_all(whole);
  fs::remove_all(streamed);
}

fbsched::config::Scenario paper_scenario() {
  return fbsched::config::load_scenario(fs::path(FBSCHED_SOURCE_DIR) /
                                        "deploy/scenarios/paper.yaml");
}

}  // namespace

TEST(SimulateStreamed, WritesTheSameBytesAsTheWholeRun) {
  expect_streamed_equals_whole(paper_scenario(), "fbsched-stream-paper");
}

TEST(SimulateStreamed, ADivergedRunIsCutWhereTheWholeRunIsCut) {
  auto sc = paper_scenario();
  for (auto& t : sc.tasks)
    if (t.kind == fbsched::config::TaskKind::control) t.pid.K = -0.96;  // unstable at once
  expect_streamed_equals_whole(sc, "fbsched-stream-diverged");
  sc = paper_scenario();
  sc.scheduler.policy.name = "open";
  sc.diverge_above = 1.0;  // diverges after t = 2 s, in the second chunk
  expect_streamed_equals_whole(sc, "fbsched-stream-open");
}

TEST(SummaryDocument, ARunWithoutFallbackCountsNone) {
  auto sc = paper_scenario();
  const auto r =
      fbsched::sim::simulate(sc, fbsched::sched::PolicyRegistry::builtin(), {false}).summary;
  EXPECT_EQ(r.fallback_invocations, 0u);
  EXPECT_TRUE(std::isnan(r.fallback_first));
  const std::string j = fbsched::report::summary_json(r);
  EXPECT_NE(j.find("\"fallback_invocations\": 0"), std::string::npos) << j;
  EXPECT_NE(j.find("\"fallback_first\": null"), std::string::npos) << j;
}
