// SPDX-License-Identifier: Apache-2.0
// The run: block of a deployment (scenario and run parameters named once) and
// the launcher's check of the scenario before it starts anything.
#include <regex>

#include "fbsched/launch/deployment.hpp"
#include "support.hpp"

namespace fbsched::launch::test {
namespace {

const fs::path kBin = FBSCHED_BIN_DIR;
const fs::path kData = FBSCHED_LAUNCH_DATA;
const fs::path kDeploy = FBSCHED_DEPLOY_DIR;

Deployment parse(const std::string& yaml, const Overrides& o = {}) {
  return parse_deployment(yaml, "d.yaml", kData, kBin, o);
}

std::string error_of(const std::string& yaml, const Overrides& o = {}) {
  try {
    (void)parse(yaml, o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

const std::string kRun = R"(run:
  scenario: scenario.yaml
  policy: ffs
  noise: 0.1
  seed: 3
processes:
  - {name: a, component: test-child}
  - {name: b, component: test-child, run_args: false}
  - {name: c, component: test-child, args: [--noise, "0"]}
  - {name: d, command: [sh]}
)";

TEST(RunBlock, IsPassedToEveryComponentOnce) {
  const Deployment d = parse(kRun);
  const std::string child = (kBin / "fbsched-test-child").string();
  const std::string scenario = (kData / "scenario.yaml").string();
  ASSERT_TRUE(d.run);
  EXPECT_EQ(d.scenario, kData / "scenario.yaml");
  EXPECT_EQ(d.run->policy, "ffs");
  EXPECT_EQ(d.run->noise, 0.1);
  EXPECT_EQ(d.run->seed, 3u);
  EXPECT_FALSE(d.run->duration);
  EXPECT_EQ(command_line(d, d.processes[0]),
            (std::vector<std::string>{child, "--scenario", scenario, "--policy", "ffs", "--noise",
                                      "0.1", "--seed", "3", "--dds-vendor", "fastdds",
                                      "--dds-domain", "0", "--id", "a"}));
  EXPECT_EQ(command_line(d, d.processes[1]),
            (std::vector<std::string>{child, "--dds-vendor", "fastdds", "--dds-domain", "0", "--id",
                                      "b"}));
  // Its own --noise stays, and is not given twice.
  EXPECT_EQ(command_line(d, d.processes[2]),
            (std::vector<std::string>{child, "--noise", "0", "--scenario", scenario, "--policy",
                                      "ffs", "--seed", "3", "--dds-vendor", "fastdds",
                                      "--dds-domain", "0", "--id", "c"}));
  EXPECT_EQ(command_line(d, d.processes[3]), (std::vector<std::string>{"sh"}));
}

TEST(RunBlock, APolicyPluginIsPassedToEveryComponentAsAnAbsolutePath) {
  // Any existing file stands in for the plug-in: the components load it, not the launcher.
  const Deployment d = parse(
      "run: {scenario: scenario.yaml, policy_plugin: scenario.yaml}\n"
      "processes:\n  - {name: a, component: test-child}\n");
  const std::string scenario = (kData / "scenario.yaml").string();
  EXPECT_EQ(d.run->policy_plugin, kData / "scenario.yaml");
  EXPECT_EQ(command_line(d, d.processes[0]),
            (std::vector<std::string>{(kBin / "fbsched-test-child").string(), "--scenario",
                                      scenario, "--policy-plugin", scenario, "--dds-vendor",
                                      "fastdds", "--dds-domain", "0", "--id", "a"}));
  const auto sc = load_run_scenario(d);
  ASSERT_TRUE(sc);
  EXPECT_EQ(sc->scheduler.policy_plugin, kData / "scenario.yaml");
  EXPECT_EQ(sc->scheduler.policy.name, "");  // the plug-in names it when a component loads it
  EXPECT_EQ(error_of("run: {scenario: scenario.yaml, policy_plugin: nope.so}\n"
                     "processes:\n  - {name: a, component: test-child}\n"),
            "d.yaml:1:47: run.policy_plugin: policy plug-in file " + (kData / "nope.so").string() +
                " not found");
}

TEST(RunBlock, SetReplacesARunParameterAndItsVariable) {
  Overrides o;
  o.vars = {{"policy", "open"}, {"duration", "2.5"}};
  const Deployment d = parse(
      "run: {scenario: scenario.yaml, policy: ffs}\nout: /r/${policy}\n"
      "processes:\n  - {name: a, component: test-child}\n",
      o);
  EXPECT_EQ(d.run->policy, "open");
  EXPECT_EQ(d.run->duration, 2.5);
  EXPECT_EQ(d.out, fs::path("/r/open"));
  const auto sc = load_run_scenario(d);
  ASSERT_TRUE(sc);
  EXPECT_EQ(sc->scheduler.policy.name, "open");
  EXPECT_DOUBLE_EQ(sc->duration, 2.5);
}

TEST(RunBlock, BadValuesNameTheirKey) {
  EXPECT_EQ(error_of("run: {scenario: scenario.yaml, noise: 2}\nprocesses: [{name: a, "
                     "component: test-child}]\n"),
            "d.yaml:1:39: run.noise: utilisation noise r must be in [0, 1]");
  EXPECT_EQ(error_of("run: {scenario: scenario.yaml, seed: -1}\nprocesses: [{name: a, "
                     "component: test-child}]\n"),
            "d.yaml:1:38: run.seed: expected an integer >= 0, got '-1'");
  EXPECT_EQ(error_of("run: {scenario: scenario.yaml, speed: 2}\nprocesses: [{name: a, "
                     "component: test-child}]\n"),
            "d.yaml:1:32: run.speed: unknown key (allowed: scenario, policy, policy_plugin, noise, "
            "seed, duration)");
  EXPECT_EQ(error_of("run: {policy: ffs}\nprocesses: [{name: a, component: test-child}]\n"),
            "d.yaml:1:6: run: names no scenario (run.scenario: the scenario file)");
  EXPECT_EQ(error_of("scenario: scenario.yaml\nrun: {scenario: scenario.yaml}\n"
                     "processes: [{name: a, component: test-child}]\n"),
            "d.yaml:2:17: run.scenario: give the scenario once: under run: or at top level, not "
            "both");
  EXPECT_EQ(error_of("vars: {policy: ffs}\nrun: {scenario: scenario.yaml}\n"
                     "processes: [{name: a, component: test-child}]\n"),
            "d.yaml:1:8: vars.policy: 'policy' is a run parameter: give it once, as run.policy");
  Overrides o;
  o.vars = {{"noise", "lots"}};
  EXPECT_EQ(error_of("run: {scenario: scenario.yaml}\nprocesses: [{name: a, component: "
                     "test-child}]\n",
                     o),
            "d.yaml: noise: --set noise=lots: expected a number, got 'lots'");
}

TEST(RunBlock, DuplicateKeyInADeploymentIsRejected) {
  EXPECT_EQ(error_of("processes:\n  - name: a\n    component: test-child\n    name: b\n"),
            "d.yaml:4:5: processes[0].name: duplicate key (first at line 2)");
  EXPECT_EQ(error_of("run:\n  scenario: scenario.yaml\n  seed: 1\n  seed: 2\n"
                     "processes: [{name: a, component: test-child}]\n"),
            "d.yaml:4:3: run.seed: duplicate key (first at line 3)");
}

TEST(RunBlock, DurationShorterThanTheSamplePeriodIsRefused) {
  TempDir tmp;
  std::ofstream(tmp.path() / "s.yaml")
      << slurp(kData / "scenario.yaml") << "metrics: {sample_period: 0.01}\n";
  const Deployment d = parse_deployment(
      "run: {scenario: s.yaml, duration: 0.005}\nprocesses: [{name: a, component: test-child}]\n",
      "d.yaml", tmp.path(), kBin);
  try {
    (void)load_run_scenario(d);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "d.yaml: run.duration: 0.005 s is shorter than the scenario's "
                 "metrics.sample_period (0.01 s)");
  }
}

// The shipped deployments name their scenario once, and it loads.
TEST(RunBlock, ShippedDeploymentsLoadAndTheirScenariosCheck) {
  TempDir tmp;
  for (const char* c : {"logger", "plant", "scheduler", "executor"}) {
    const fs::path exe = tmp.path() / (std::string("fbsched-") + c);
    std::ofstream(exe) << "#!/bin/sh\n";
    fs::permissions(exe, fs::perms::owner_all);
  }
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kDeploy)) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    SCOPED_TRACE(entry.path().string());
    const Deployment d = load_deployment(entry.path(), tmp.path());
    ASSERT_TRUE(d.run);
    const auto sc = load_run_scenario(d);
    ASSERT_TRUE(sc);
    EXPECT_EQ(sc->scheduler.policy.name, d.run->policy.value_or("ffs"));
    for (const ProcessSpec& p : d.processes) {
      const auto argv = command_line(d, p);
      EXPECT_EQ(std::count(argv.begin(), argv.end(), "--scenario"), 1) << p.name;
      EXPECT_EQ(std::count(argv.begin(), argv.end(), "--policy"), 1) << p.name;
    }
  }
  EXPECT_GE(n, 5);
}

// ---- fbsched-launch end to end -------------------------------------------

class RunLaunch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { become_subreaper(); }
  void TearDown() override { reap_orphans(); }
  [[nodiscard]] fs::path out() const { return tmp_.path() / "out"; }
  TempDir tmp_;
};

TEST_F(RunLaunch, RunParametersReachEveryComponent) {
  Launcher l(tmp_.path(), {(kData / "run.yaml").string(), "--out", out().string(), "--set",
                           "seed=9", "--run-id", "t9"});
  ASSERT_EQ(l.wait(), 0) << l.err();
  const std::string scenario = (kData / "scenario.yaml").string();
  const auto a = lines_of(slurp(out() / "a.txt"));
  ASSERT_GE(a.size(), 1u);
  EXPECT_EQ(std::vector<std::string>(a.begin() + 1, a.end() - 1),
            (std::vector<std::string>{"dump",         (out() / "a.txt").string(),
                                      "--scenario",   scenario,
                                      "--policy",     "ideal",
                                      "--noise",      "0.05",
                                      "--seed",       "9",
                                      "--duration",   "0.5",
                                      "--dds-vendor", "fastdds",
                                      "--dds-domain", "0",
                                      "--id",         "a",
                                      "--run-id",     "t9"}));
  const std::string b = slurp(out() / "b.txt");
  EXPECT_NE(b.find("--policy\nopen\n--scenario\n" + scenario + "\n--noise\n"), std::string::npos)
      << b;
  EXPECT_EQ(b.find("ideal"), std::string::npos) << b;
  EXPECT_EQ(slurp(out() / "c.txt").find("--scenario"), std::string::npos);
  EXPECT_EQ(slurp(out() / "logs" / "tool.log"), "ideal 0.05 9 0.5\n");
}

// A scenario file with a key given twice: one line naming its file, line and
// key, exit 2, and no process started (not even its log directory).
TEST_F(RunLaunch, BadScenarioIsRefusedBeforeAnythingStarts) {
  std::string scenario = slurp(kData / "scenario.yaml");
  scenario.replace(scenario.find("    h_max: 0.007\n"), 0, "    period: 0.004\n");
  std::ofstream(tmp_.path() / "s.yaml") << scenario;
  const fs::path pids = tmp_.path() / "pids";
  std::ofstream(tmp_.path() / "d.yaml")
      << "run: {scenario: s.yaml, policy: ffs}\nprocesses:\n"
         "  - {name: a, component: test-child, args: [pidfile, \""
      << pids.string() << "\", wait], until: stop}\n"
      << "  - {name: b, component: test-child, args: [pidfile, \"" << pids.string() << "\"]}\n";
  for (const std::vector<std::string>& extra : {std::vector<std::string>{}, {"--dry-run"}}) {
    std::vector<std::string> args{(tmp_.path() / "d.yaml").string(), "--out", out().string()};
    args.insert(args.end(), extra.begin(), extra.end());
    Launcher l(tmp_.path(), args);
    EXPECT_EQ(l.wait(), 2);
    const auto err = lines_of(l.err());
    ASSERT_EQ(err.size(), 1u) << l.err();
    EXPECT_EQ(err[0], "fbsched-launch: " + (tmp_.path() / "s.yaml").string() +
                          ":16:5: tasks[0].period: duplicate key (first at line 15)");
    EXPECT_FALSE(fs::exists(out())) << "nothing may start for a bad scenario";
    EXPECT_FALSE(fs::exists(pids));
  }
}

// The older top-level `scenario:` is checked the same way; so is a bad value.
TEST_F(RunLaunch, InvalidScenarioNamedAtTopLevelIsRefusedToo) {
  std::string scenario = slurp(kData / "scenario.yaml");
  scenario.replace(scenario.find("u_ref: 0.85"), 11, "u_ref: 1.5");
  std::ofstream(tmp_.path() / "s.yaml") << scenario;
  std::ofstream(tmp_.path() / "d.yaml")
      << "scenario: s.yaml\nprocesses:\n  - {name: a, component: test-child}\n";
  Launcher l(tmp_.path(), {(tmp_.path() / "d.yaml").string(), "--out", out().string()});
  EXPECT_EQ(l.wait(), 2);
  const auto err = lines_of(l.err());
  ASSERT_EQ(err.size(), 1u) << l.err();
  EXPECT_TRUE(std::regex_search(
      err[0], std::regex("^fbsched-launch: .*/s\\.yaml:19:10: scheduler\\.u_ref: U_R must lie in "
                         "\\(0, 1\\], got 1\\.5$")))
      << err[0];
  EXPECT_FALSE(fs::exists(out()));
}

}  // namespace
}  // namespace fbsched::launch::test
