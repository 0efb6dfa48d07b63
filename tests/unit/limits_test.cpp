// SPDX-License-Identifier: Apache-2.0
// Input limits (issue 11, point 5): every scenario value that sizes memory or
// run time has a limit, checked at its key; input files that are not regular
// or are too large are refused; messages never repeat a huge value. Each case
// an outside fuzzer found is here, with the exact message.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "fbsched/config/scenario.hpp"
#include "fbsched/config/yaml.hpp"

namespace fbsched::config {
namespace {

const std::string kValid = R"(name: t
duration: 1.0
plant:
  transfer_function: {num: [1000], den: [0.5, 1, 0]}
loops:
  - name: x
target:
  waypoints: [{t: 0, p: [0]}, {t: 1, p: [1]}]
tasks:
  - name: c
    kind: control
    loop: x
    period: 0.003
    h_max: 0.007
    exec_time: {mean: [0.001]}
scheduler:
  u_ref: 0.85
)";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// The whole message of the ConfigError parsing `yaml` throws.
std::string error_of(const std::string& yaml) {
  try {
    (void)parse_scenario(yaml, "s.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

std::string load_error(const std::filesystem::path& file) {
  try {
    (void)load_scenario(file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "fbsched-limits-XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// ---- the cases the outside fuzzer found ----

TEST(Limits, AWindowOfTwoEMinus32IsRefusedNotAZeroStep) {
  EXPECT_EQ(error_of(with("duration: 1.0\n", "duration: 1.0\nmetrics: {window: 2e-32}\n")),
            "s.yaml:3:19: metrics.window: must divide 1 s and be at least 0.001 s, got 2e-32");
}

TEST(Limits, APeriodOfAFewNanosecondsIsRefused) {
  EXPECT_EQ(error_of(with("period: 0.003", "period: 3e-9")),
            "s.yaml:13:13: tasks[0].period: must be in [1e-5 s, 1000 s], got 3e-09");
  EXPECT_EQ(error_of(with("u_ref: 0.85", "u_ref: 0.85\n  period: 1e-9")),
            "s.yaml:18:11: scheduler.period: must be in [1e-5 s, 1000 s], got 1e-09");
}

TEST(Limits, ADurationOf65535IsTooManyGridPointsAtTheDuration) {
  EXPECT_EQ(error_of(with("duration: 1.0", "duration: 65535")),
            "s.yaml:2:11: duration: a run of 65535 s at metrics.sample_period 0.001 s has too "
            "many grid points (6.5535e7), at most 1e7 are allowed: shorten the run");
}

TEST(Limits, ADurationOver86400IsRefused) {
  EXPECT_EQ(error_of(with("duration: 1.0", "duration: 601446.7")),
            "s.yaml:2:11: duration: must be in (0, 86400] seconds, got 601447");
}

TEST(Limits, ASamplePeriodOf1eMinus8IsRefused) {
  EXPECT_EQ(error_of(with("duration: 1.0\n", "duration: 1.0\nmetrics: {sample_period: 1e-8}\n")),
            "s.yaml:3:26: metrics.sample_period: must be at least 1e-6 s, got 1e-08");
}

TEST(Limits, AGridTooFineForTheDurationIsNamedAtTheDuration) {
  EXPECT_EQ(error_of(with("duration: 1.0\n", "duration: 20\nmetrics: {sample_period: 1e-6}\n")),
            "s.yaml:2:11: duration: a run of 20 s at metrics.sample_period 1e-6 s has "
            "too many grid points (2e7), at most 1e7 are allowed: shorten the run");
  // Without a duration (4 s) no grid, window or job count can exceed its limit:
  // 4 s / 1e-6 s = 4e6 grid points, and 17 x 4 s / 1e-5 s = 6.8e6 jobs.
}

TEST(Limits, TooManyJobsAtTheNominalPeriodsIsNamedAtTheDuration) {
  const std::string yaml =
      with("duration: 1.0", "duration: 3600") + "metrics: {sample_period: 0.01}\n";
  std::string s = yaml;
  s.replace(s.find("period: 0.003"), 13, "period: 0.0002");
  s.replace(s.find("h_max: 0.007"), 12, "h_max: 0.0002");
  // 3600 s x (1/0.0002 + 1/0.02) = 1.818e7 jobs.
  EXPECT_EQ(error_of(s),
            "s.yaml:2:11: duration: a run of 3600 s at the nominal task periods releases too many "
            "jobs (1.818e7), at most 1e7 are allowed: shorten the run or lengthen the periods");
}

TEST(Limits, AThreeMegabyteTaskNameIsRefusedWithAShortMessage) {
  const std::string name(3'000'000, 'n');
  const std::string msg = error_of(with("name: c", "name: " + name));
  EXPECT_EQ(msg, "s.yaml:10:11: tasks[0].name: '" + std::string(60, 'n') +
                     "...' (3000000 bytes) is not a valid task name (letters, digits, '_', '-', "
                     "'.'; at most 32 bytes)");
}

TEST(Limits, NamesThatWouldBreakCsvJsonOrPathsAreRefused) {
  EXPECT_EQ(error_of(with("name: c", "name: \"a,b\"")),
            "s.yaml:10:11: tasks[0].name: 'a,b' is not a valid task name (letters, digits, '_', "
            "'-', '.'; at most 32 bytes)");
  // A control character is shown as '?', invalid UTF-8 is refused like any other byte.
  EXPECT_EQ(error_of(with("  - name: x", "  - name: \"x\\ty\"")),
            "s.yaml:6:11: loops[0].name: 'x?y' is not a valid loop name (letters, digits, '_', "
            "'-', '.'; at most 32 bytes)");
  EXPECT_NE(error_of(with("  - name: x", "  - name: \"x\\xff\"")).find("is not a valid loop name"),
            std::string::npos);
  EXPECT_EQ(error_of(with("name: t", "name: ../elsewhere")),
            "s.yaml:1:7: name: '../elsewhere' is not a valid scenario name (letters, digits, '_', "
            "'-', '.'; at most 64 bytes)");
}

TEST(Limits, AnErrorNeverRepeatsAHugeValue) {
  // 1 MB: the most a file can carry (kMaxInputFileBytes); the fuzzer's was 10 MB.
  const std::string huge(1'000'000, '7');
  const std::string msg = error_of(with("duration: 1.0", "duration: x" + huge));
  EXPECT_EQ(msg, "s.yaml:2:11: duration: expected a number, got 'x" + std::string(59, '7') +
                     "...' (1000001 bytes)");
  // A huge unknown key: the key path is cut too.
  const std::string key(1'000'000, 'k');
  EXPECT_LT(error_of(kValid + key + ": 1\n").size(), 400u);
}

TEST(Limits, AKeyWithALineBreakGivesAOneLineMessage) {
  // Found by fuzz_deployment: yaml-cpp reads a NUL in a plain key as a line break.
  EXPECT_EQ(
      error_of(kValid + "\"a\\nb\": 1\n"),
      "s.yaml:18:1: a?b: unknown key (allowed: name, duration, seed, scheduling, noise, "
      "exec_noise_variance, metrics, plant, loops, pid, target, tasks, scheduler, load, sweep)");
}

TEST(Limits, TooManyTasksLoopsOrPlantStatesAreRefused) {
  std::string tasks = "tasks:\n";
  for (int i = 0; i < 17; ++i)
    tasks += "  - {name: o" + std::to_string(i) + ", period: 0.01, exec_time: {mean: [0]}}\n";
  std::string s = kValid;
  s.replace(s.find("tasks:\n"), 7,
            tasks +
                "  - name: c2\n    kind: other\n    period: 1\n"
                "    exec_time: {mean: [0]}\n");
  // (The extra tasks come before the control task; only the count matters here.)
  EXPECT_NE(error_of(s).find("tasks: has 19 items, at most 16 allowed"), std::string::npos)
      << error_of(s);
  EXPECT_EQ(error_of(with("den: [0.5, 1, 0]", "den: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]")),
            "s.yaml:4:41: plant.transfer_function.den: has 10 items, at most 9 allowed");
}

TEST(Limits, AOneHourRunOfThePaperIsLegal) {
  Scenario sc =
      load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) / "deploy/scenarios/paper.yaml");
  RunOverrides o;
  o.duration = 3600.0;
  apply(sc, o);
  EXPECT_EQ(sc.duration, 3600.0);
  EXPECT_EQ(run_size_problem(sc), "");
}

TEST(Limits, ADurationOverrideIsCheckedLikeTheFile) {
  Scenario sc = parse_scenario(kValid, "s.yaml");
  sc.source = "s.yaml";
  RunOverrides o;
  o.duration = 65535.0;
  try {
    apply(sc, o);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "s.yaml: duration: overridden to 65535 s: a run of 65535 s at "
                 "metrics.sample_period 0.001 s has too many grid points (6.5535e7), at most 1e7 "
                 "are allowed: shorten the run");
  }
  o.duration = 1e6;
  EXPECT_THROW(apply(sc, o), ConfigError);
}

// ---- input files ----

TEST(Limits, ADeviceIsNotReadAsAScenario) {
  EXPECT_EQ(load_error("/dev/zero"),
            "/dev/zero: scenario file is not a regular file (a device, FIFO or directory cannot be "
            "read)");
}

TEST(Limits, AFifoIsRefusedWithoutOpeningIt) {
  const TempDir dir;
  const auto fifo = dir.path() / "s.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO with no writer would block for ever: the check comes first.
  EXPECT_EQ(load_error(fifo), fifo.string() +
                                  ": scenario file is not a regular file (a device, FIFO or "
                                  "directory cannot be read)");
  EXPECT_EQ(load_error(dir.path()), dir.path().string() +
                                        ": scenario file is not a regular file (a device, FIFO or "
                                        "directory cannot be read)");
}

TEST(Limits, AFileOverOneMebibyteIsRefused) {
  const TempDir dir;
  const auto big = dir.path() / "big.yaml";
  {
    std::ofstream out(big);
    out << "# " << std::string(kMaxInputFileBytes, 'x') << "\n";
  }
  EXPECT_EQ(load_error(big), big.string() +
                                 ": scenario file is too large (1048579 bytes, at most "
                                 "1024 KiB)");
  // One at the cap is read (and then fails only for what it holds).
  const auto edge = dir.path() / "edge.yaml";
  {
    std::ofstream out(edge);
    const std::string body = kValid + "# ";
    out << body << std::string(kMaxInputFileBytes - body.size() - 1, 'x') << "\n";
  }
  EXPECT_EQ(std::filesystem::file_size(edge), kMaxInputFileBytes);
  EXPECT_EQ(load_scenario(edge).name, "t");
}

TEST(Limits, ASymbolicLinkToARegularFileIsRead) {
  const TempDir dir;
  const auto file = dir.path() / "s.yaml";
  {
    std::ofstream out(file);
    out << kValid;
  }
  const auto link = dir.path() / "link.yaml";
  std::filesystem::create_symlink(file, link);
  EXPECT_EQ(load_scenario(link).name, "t");
}

TEST(Limits, QuoteCutsAndMasks) {
  EXPECT_EQ(quote("abc"), "'abc'");
  EXPECT_EQ(quote(std::string(60, 'a')), "'" + std::string(60, 'a') + "'");
  EXPECT_EQ(quote(std::string(61, 'a')), "'" + std::string(60, 'a') + "...' (61 bytes)");
  EXPECT_EQ(quote("a\nb\x7f"), "'a?b?'");
}

}  // namespace
}  // namespace fbsched::config
