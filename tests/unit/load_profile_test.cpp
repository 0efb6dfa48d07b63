// SPDX-License-Identifier: Apache-2.0
// Issue 15 point 6: the load profiles (scenario key `load`, and the shipped
// step/ramp150/bursty/slow-cpu scenarios). Each profile's tables and its
// effect on seed 1 are pinned exactly; the default reproduces today's outputs
// byte for byte.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/core/exec_time.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/sched/classic.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/simulate.hpp"

using fbsched::config::LoadProfile;
using fbsched::config::Scenario;

namespace {

const std::filesystem::path kDir = std::filesystem::path(FBSCHED_SOURCE_DIR) / "deploy/scenarios";

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr const char* kLoad = "load: {profile: paper, exec_scale: 1.0}\n";

Scenario with_load(const std::string& load) {
  std::string text = read_text(kDir / "paper.yaml");
  const auto at = text.find(kLoad);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, std::string(kLoad).size(), load);
  return fbsched::config::parse_scenario(text, "variant.yaml", kDir);
}

std::vector<std::pair<double, double>> table(const fbsched::core::ExecProfile& p) {
  std::vector<std::pair<double, double>> out;
  for (const auto& s : p.segments) out.emplace_back(s.start, s.mean);
  return out;
}
using T = std::vector<std::pair<double, double>>;

std::string g10(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

fbsched::sim::RunResult run(Scenario sc, const std::string& policy, double r,
                            bool log_jobs = false) {
  auto reg = fbsched::sched::PolicyRegistry::builtin();
  fbsched::sched::register_classic_policies(reg);
  sc.scheduler.policy.name = policy;
  sc.utilisation_noise = r;
  sc.seed = 1;
  return fbsched::sim::simulate(sc, reg, {log_jobs});
}

}  // namespace

TEST(ExecProfile, LinearInterpolatesBetweenStartsAndHoldsTheLastMean) {
  fbsched::core::ExecProfile p;
  p.segments = {{0.0, 1.0}, {2.0, 3.0}, {3.0, 1.0}};
  EXPECT_DOUBLE_EQ(p.mean_at(1.0), 1.0);  // step by default
  p.linear = true;
  EXPECT_DOUBLE_EQ(p.mean_at(0.0), 1.0);
  EXPECT_DOUBLE_EQ(p.mean_at(1.0), 2.0);
  EXPECT_DOUBLE_EQ(p.mean_at(2.5), 2.0);
  EXPECT_DOUBLE_EQ(p.mean_at(3.0), 1.0);
  EXPECT_DOUBLE_EQ(p.mean_at(9.0), 1.0);
}

TEST(LoadProfile, ShippedFilesArePaperYamlWithAnotherLoadLine) {
  const std::string paper = read_text(kDir / "paper.yaml");
  for (const char* name : {"step", "ramp150", "bursty", "slow-cpu"}) {
    std::istringstream in(read_text(kDir / (std::string(name) + ".yaml")));
    std::string line, back;
    int load_lines = 0;
    while (std::getline(in, line)) {
      if (line.rfind("# Load profile (", 0) == 0 || line.rfind("# This file is paper.yaml", 0) == 0)
        continue;
      if (line == std::string("name: ") + name) line = "name: paper";
      if (line.rfind("load: ", 0) == 0) {
        line = std::string(kLoad, std::string(kLoad).size() - 1);
        ++load_lines;
      }
      back += line + "\n";
    }
    EXPECT_EQ(load_lines, 1) << name;
    EXPECT_EQ(back, paper) << name << ".yaml differs from paper.yaml beyond its name and load";
  }
}

TEST(LoadProfile, TablesOfEachProfile) {
  const Scenario paper = fbsched::config::load_scenario(kDir / "paper.yaml");
  EXPECT_EQ(paper.load.profile, LoadProfile::paper);
  EXPECT_EQ(table(paper.tasks[0].exec), (T{{0, 0.0006}, {1, 0.0012}, {2, 0.0012}, {3, 0.0012}}));

  const Scenario step = fbsched::config::load_scenario(kDir / "step.yaml");
  EXPECT_EQ(step.load.profile, LoadProfile::step);
  EXPECT_EQ(table(step.tasks[0].exec), (T{{0, 0.0006}, {1, 0.0012}, {3, 0.0006}}));
  EXPECT_EQ(table(step.tasks[1].exec), (T{{0, 0.0004}, {1, 0.0012}, {3, 0.0004}}));
  EXPECT_EQ(table(step.tasks[2].exec), (T{{0, 0.0010}, {1, 0.0020}, {3, 0.0010}}));

  const Scenario ramp = fbsched::config::load_scenario(kDir / "ramp150.yaml");
  for (const auto& t : ramp.tasks) EXPECT_TRUE(t.exec.linear);
  // U at 0 = 0.6/3 + 0.4/4 + 1/5 = 0.5, so f = 3.
  EXPECT_EQ(table(ramp.tasks[0].exec), (T{{0, 0.0006}, {4, 0.0006 * 3.0}}));
  EXPECT_NEAR(ramp.tasks[2].exec.mean_at(2.0), 0.002, 1e-15);
  double u_end = 0.0;
  for (const auto& t : ramp.tasks) u_end += t.exec.mean_at(4.0) / t.period;
  EXPECT_NEAR(u_end, 1.5, 1e-12);

  const Scenario bursty = fbsched::config::load_scenario(kDir / "bursty.yaml");
  EXPECT_EQ(table(bursty.tasks[0].exec), (T{{0, 0.0012}}));
  EXPECT_EQ(table(bursty.tasks[1].exec), (T{{0, 0.0012}}));
  const auto& b = bursty.tasks[2].exec;
  ASSERT_EQ(b.segments.size(), 27u);  // 13 bursts from 0.2 s to 3.9 s
  EXPECT_EQ(b.segments[1].start, 0.2);
  EXPECT_EQ(b.segments[2].start, 0.3);
  EXPECT_EQ(b.segments[25].start, 3.8);
  EXPECT_EQ(b.segments[26].start, 3.9);
  EXPECT_DOUBLE_EQ(b.mean_at(0.25), 0.002);
  EXPECT_DOUBLE_EQ(b.mean_at(0.35), 0.001);

  const Scenario slow = fbsched::config::load_scenario(kDir / "slow-cpu.yaml");
  EXPECT_DOUBLE_EQ(slow.load.exec_scale, 1.5);
  EXPECT_EQ(table(slow.tasks[2].exec),
            (T{{0, 0.0010 * 1.5}, {1, 0.0020 * 1.5}, {2, 0.0020 * 1.5}, {3, 0.0015 * 1.5}}));
  EXPECT_DOUBLE_EQ(slow.scheduler.exec_time, 0.0001 * 1.5);
}

TEST(LoadProfile, BadValuesAreRefusedWithFileLineAndKey) {
  for (const char* bad : {"load: {profile: sawtooth}\n", "load: {exec_scale: 0}\n",
                          "load: {exec_scale: 250}\n", "load: {shape: paper}\n"}) {
    try {
      (void)with_load(bad);
      ADD_FAILURE() << bad;
    } catch (const fbsched::config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("variant.yaml:"), std::string::npos) << e.what();
    }
  }
  // The FS job may not outgrow its period: 0.0001 s x 100 = 0.01 s fits 0.02 s, x 250 is
  // refused by the range; with a 0.0005 s FS job, x 50 reaches the period.
  EXPECT_NO_THROW((void)with_load("load: {exec_scale: 100}\n"));
  std::string text = read_text(kDir / "paper.yaml");
  text.replace(text.find("exec_time: 0.0001"), 17, "exec_time: 0.0005");
  text.replace(text.find(kLoad), std::string(kLoad).size(), "load: {exec_scale: 50}\n");
  try {
    (void)fbsched::config::parse_scenario(text, "variant.yaml", kDir);
    ADD_FAILURE() << "FS job as long as its period accepted";
  } catch (const fbsched::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no shorter than the scheduler period"), std::string::npos)
        << e.what();
  }
}

TEST(LoadProfile, DefaultReproducesTodaysOutputsByteForByte) {
  // Today's file had no load key: the explicit default changes no byte.
  std::string text = read_text(kDir / "paper.yaml");
  text.erase(text.find(kLoad), std::string(kLoad).size());
  Scenario before = fbsched::config::parse_scenario(text, "paper.yaml", kDir);
  before.source = kDir / "paper.yaml";
  const Scenario now = fbsched::config::load_scenario(kDir / "paper.yaml");
  const auto dir =
      std::filesystem::temp_directory_path() / ("fbsched-load-" + std::to_string(::getpid()));
  for (const auto& [policy, r] :
       {std::pair<const char*, double>{"ffs", 0.1}, {"ideal", 0.0}, {"open", 0.0}}) {
    fbsched::report::write_outputs(run(now, policy, r, true), dir / "a");
    fbsched::report::write_outputs(run(before, policy, r, true), dir / "b");
    std::size_t files = 0;
    for (const auto& f : std::filesystem::directory_iterator(dir / "a")) {
      // summary.json: all but its provenance (when and where), docs/outputs.md.
      const std::string a(fbsched::report::comparable_summary(read_text(f.path())));
      EXPECT_FALSE(a.empty());
      EXPECT_EQ(a, fbsched::report::comparable_summary(read_text(dir / "b" / f.path().filename())))
          << policy << " " << f.path();
      ++files;
    }
    EXPECT_EQ(files, 6u);
  }
  std::filesystem::remove_all(dir);
  EXPECT_EQ(g10(run(now, "ideal", 0.0).summary.mean_error), "0.0005077272278");
  EXPECT_EQ(g10(run(now, "ffs", 0.1).summary.mean_error), "0.0005079885445");
}

// Each profile's effect on seed 1, exactly (docs/results.md, "Load profiles"):
// mean tracking error [m] as %.10g, and deadline misses of tau1, tau2, tau3.
// A run whose error leaves metrics.diverge_above (1e6 m) at a sample stops there as
// diverged: its figures cover the time it reached. One whose plant's trajectory
// leaves it between samples (ramp150's open loop, tau2 starved) is diverged too,
// and not cut.
TEST(LoadProfile, EffectOnSeed1) {
  struct Pin {
    const char* profile;
    const char* policy;
    const char* error;
    std::vector<std::uint64_t> misses;
    bool diverged = false;
  };
  const std::vector<Pin> pins{
      {"paper", "open", "1.264790665", {220, 567, 0}},
      {"paper", "ideal", "0.0005077272278", {176, 238, 0}},
      {"paper", "ffs", "0.0005079885445", {143, 306, 0}},
      {"step", "open", "14692.63748", {170, 394, 0}, true},
      {"step", "ideal", "0.000506640526", {196, 411, 0}},
      {"step", "ffs", "0.0005065196336", {169, 509, 0}},
      {"ramp150", "open", "2507913.034", {550, 568, 0}, true},  // on the grid: not cut
      {"ramp150", "ideal", "0.00101305587", {130, 260, 0}},
      {"ramp150", "ffs", "0.0005844109188", {77, 228, 0}},
      {"bursty", "open", "0.0006539847109", {141, 728, 0}},
      {"bursty", "ideal", "0.0005722374664", {1, 95, 0}},
      {"bursty", "ffs", "0.0005226170492", {2, 170, 0}},
      {"slow-cpu", "open", "2085.803239", {998, 766, 0}},
      {"slow-cpu", "ideal", "18558.29688", {69, 259, 0}, true},
      {"slow-cpu", "ffs", "22390.98007", {76, 309, 0}, true},
  };
  for (const auto& pin : pins) {
    const Scenario sc = fbsched::config::load_scenario(kDir / (std::string(pin.profile) + ".yaml"));
    const auto r = run(sc, pin.policy, std::string(pin.policy) == "ffs" ? 0.1 : 0.0);
    EXPECT_EQ(g10(r.summary.mean_error), pin.error) << pin.profile << " " << pin.policy;
    std::vector<std::uint64_t> misses;
    for (const auto& t : r.summary.tasks) misses.push_back(t.deadline_misses);
    EXPECT_EQ(misses, pin.misses) << pin.profile << " " << pin.policy;
    EXPECT_EQ(r.summary.verdict.kind == fbsched::sim::Verdict::Kind::diverged, pin.diverged)
        << pin.profile << " " << pin.policy;
  }
}
