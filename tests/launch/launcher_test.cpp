// SPDX-License-Identifier: Apache-2.0
// fbsched-launch end to end, with fbsched-test-child standing in for the components.
#include <signal.h>

#include <algorithm>
#include <cstdlib>
#include <regex>

#include "support.hpp"

namespace fbsched::launch::test {
namespace {

const fs::path kData = FBSCHED_LAUNCH_DATA;

class LauncherTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { become_subreaper(); }
  void TearDown() override { reap_orphans(); }

  // Runs a shipped deployment with --out in this test's directory.
  std::unique_ptr<Launcher> launch(const std::string& deployment,
                                   std::vector<std::string> extra = {}) {
    std::vector<std::string> args{(kData / deployment).string(), "--out", out().string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Launcher>(tmp_.path(), args);
  }
  [[nodiscard]] fs::path out() const { return tmp_.path() / "out"; }
  [[nodiscard]] std::string log(const std::string& name) const {
    return slurp(out() / "logs" / (name + ".log"));
  }

  TempDir tmp_;
};

TEST_F(LauncherTest, RunEndsWhenExitProcessesFinishAndServersGetSigterm) {
  auto l = launch("normal.yaml");
  ASSERT_EQ(l->wait(), 0) << l->err();
  const auto pids = wait_pids(out() / "server.pid", 1);
  const auto worker = wait_pids(out() / "worker.pid", 1);
  ASSERT_EQ(pids.size(), 1u);
  ASSERT_EQ(worker.size(), 1u);
  // The server stopped through its SIGTERM handler, not by being killed.
  EXPECT_NE(log("server").find("@status stopping 0 got SIGTERM"), std::string::npos)
      << log("server");
  EXPECT_NE(log("worker").find("@status running 0.5 half way"), std::string::npos);
  // A line per state change, then the results table from summary.json.
  const std::string o = l->out();
  EXPECT_NE(o.find("server (pid " + std::to_string(pids[0]) + "): ready t=0.000"),
            std::string::npos)
      << o;
  EXPECT_NE(o.find("worker (pid " + std::to_string(worker[0]) + "): running t=0.500  half way"),
            std::string::npos)
      << o;
  EXPECT_NE(o.find("results: scenario launch-test, policy ffs"), std::string::npos) << o;
  EXPECT_EQ(l->err(), "");
  expect_gone({pids[0], worker[0]});
}

TEST_F(LauncherTest, QuietPrintsOnlyTheResultsTable) {
  auto l = launch("normal.yaml", {"--quiet"});
  ASSERT_EQ(l->wait(), 0) << l->err();
  const std::string o = l->out();
  EXPECT_EQ(o.rfind("results: scenario launch-test", 0), 0u) << o;
  EXPECT_EQ(o.find("fbsched-launch"), std::string::npos) << o;
  EXPECT_EQ(l->err(), "");
}

class KillOne : public LauncherTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(KillOne, KillingAnyComponentStopsTheRestAndNamesIt) {
  auto l = launch("three.yaml");
  std::vector<pid_t> all;
  pid_t victim = 0;
  for (const char* name : {"plant", "executor", "scheduler"}) {
    const auto p = wait_pids(out() / (std::string(name) + ".pid"), 1);
    ASSERT_EQ(p.size(), 1u) << name;
    all.push_back(p[0]);
    if (std::string(name) == GetParam()) victim = p[0];
  }
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  EXPECT_EQ(l->wait(), 1);
  const std::string e = l->err();
  EXPECT_NE(e.find("component '" + std::string(GetParam()) + "' (pid " + std::to_string(victim) +
                   ") was killed by signal 9 (Killed)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("run failed"), std::string::npos) << e;
  // The others were stopped with SIGTERM, cleanly.
  for (const char* name : {"plant", "executor", "scheduler"}) {
    if (std::string(name) != GetParam()) {
      EXPECT_NE(log(name).find("got SIGTERM"), std::string::npos) << name;
    }
  }
  expect_gone(all);
}

INSTANTIATE_TEST_SUITE_P(EachComponent, KillOne,
                         ::testing::Values("plant", "executor", "scheduler"));

TEST_F(LauncherTest, AFailingProcessIsRestartedUpToItsLimitThenEndsTheRun) {
  auto l = launch("restart.yaml");
  EXPECT_EQ(l->wait(), 1);
  // The first start and two restarts, each a new process.
  const auto flaky = wait_pids(out() / "flaky.pid", 3);
  ASSERT_EQ(flaky.size(), 3u);
  EXPECT_NE(flaky[0], flaky[1]);
  EXPECT_NE(flaky[1], flaky[2]);
  const std::string o = l->out(), e = l->err();
  EXPECT_NE(o.find("restarting component 'flaky' in 0.2 s (restart 1 of 2)"), std::string::npos)
      << o;
  // The back-off doubles.
  EXPECT_NE(o.find("restarting component 'flaky' in 0.4 s (restart 2 of 2)"), std::string::npos)
      << o;
  EXPECT_NE(
      o.find("component 'flaky' restarted (pid " + std::to_string(flaky[2]) + ", restart 2 of 2)"),
      std::string::npos)
      << o;
  EXPECT_NE(e.find("component 'flaky' (pid " + std::to_string(flaky[2]) + ") exited with status 5"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("component 'flaky': no restart left (restart_limit 2)"), std::string::npos) << e;
  // One log for all three, each restart marked.
  const std::string lg = log("flaky");
  EXPECT_NE(lg.find("fbsched-launch: restart 1 of 2"), std::string::npos) << lg;
  EXPECT_NE(lg.find("fbsched-launch: restart 2 of 2"), std::string::npos) << lg;
  auto all = flaky;
  all.push_back(wait_pids(out() / "worker.pid", 1).at(0));
  expect_gone(all);
}

TEST_F(LauncherTest, AProcessThatIsNotRequiredMayFailWithoutEndingTheRun) {
  auto l = launch("optional.yaml");
  EXPECT_EQ(l->wait(), 0) << l->err();
  const std::string o = l->out(), e = l->err();
  EXPECT_NE(e.find("component 'helper'"), std::string::npos) << e;
  EXPECT_NE(e.find("exited with status 5"), std::string::npos) << e;
  EXPECT_NE(o.find("component 'helper' is not required; the run goes on without it"),
            std::string::npos)
      << o;
  EXPECT_NE(o.find("run finished"), std::string::npos) << o;
}

TEST_F(LauncherTest, AKilledSchedulerIsRestartedAndTheRunGoesOn) {
  auto l = launch("respawn.yaml");
  const auto first = wait_pids(out() / "scheduler.pid", 1);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(::kill(first[0], SIGKILL), 0);
  const auto both = wait_pids(out() / "scheduler.pid", 2);
  ASSERT_EQ(both.size(), 2u);
  // Killed again, with no restart left: not required, so the run still goes on.
  ASSERT_EQ(::kill(both[1], SIGKILL), 0);
  const auto executor = wait_pids(out() / "executor.pid", 1);
  ASSERT_EQ(executor.size(), 1u);
  const std::string not_required = "component 'scheduler' is not required";
  for (int i = 0; i < 100 && l->out().find(not_required) == std::string::npos; ++i)
    ::usleep(50'000);
  EXPECT_NE(l->out().find(not_required), std::string::npos) << l->out();
  EXPECT_EQ(::kill(executor[0], 0), 0) << "the executor still runs";
  // The run is stopped from outside; the executor gets SIGTERM.
  ASSERT_EQ(::kill(l->pid(), SIGTERM), 0);
  EXPECT_EQ(l->wait(), 128 + SIGTERM);
  const std::string e = l->err();
  EXPECT_NE(e.find("component 'scheduler' (pid " + std::to_string(both[0]) +
                   ") was killed by signal 9 (Killed)"),
            std::string::npos)
      << e;
  EXPECT_NE(log("executor").find("got SIGTERM"), std::string::npos);
  expect_gone({both[0], both[1], executor[0]});
}

TEST_F(LauncherTest, NonZeroExitIsReportedWithTheLastLinesOfTheLog) {
  auto l = launch("fail.yaml");
  EXPECT_EQ(l->wait(), 1);
  const auto worker = wait_pids(out() / "worker.pid", 1);
  const auto server = wait_pids(out() / "server.pid", 1);
  ASSERT_EQ(worker.size(), 1u);
  const std::string e = l->err();
  EXPECT_NE(
      e.find("component 'worker' (pid " + std::to_string(worker[0]) + ") exited with status 5"),
      std::string::npos)
      << e;
  EXPECT_NE(e.find("  | first line"), std::string::npos) << e;
  EXPECT_NE(e.find("  | boom: the plant diverged"), std::string::npos) << e;
  expect_gone({worker[0], server.at(0)});
}

TEST_F(LauncherTest, CrashIsReportedWithTheSignal) {
  auto l = launch("crash.yaml");
  EXPECT_EQ(l->wait(), 1);
  const std::string e = l->err();
  EXPECT_NE(e.find("component 'worker'"), std::string::npos) << e;
  EXPECT_NE(e.find("was killed by signal 6 (Aborted)"), std::string::npos) << e;
  expect_gone(wait_pids(out() / "server.pid", 1));
}

TEST_F(LauncherTest, ServerFailingOnItsOwnEndsTheRun) {
  auto l = launch("server_fails.yaml");
  EXPECT_EQ(l->wait(), 1);
  const std::string e = l->err();
  EXPECT_NE(e.find("component 'scheduler'"), std::string::npos) << e;
  EXPECT_NE(e.find("exited with status 5"), std::string::npos) << e;
  EXPECT_NE(e.find("  | lost the executor"), std::string::npos) << e;
  expect_gone(wait_pids(out() / "executor.pid", 1));
}

TEST_F(LauncherTest, SigintIsForwardedAndExits130) {
  auto l = launch("three.yaml");
  std::vector<pid_t> all;
  for (const char* name : {"plant", "executor", "scheduler"})
    all.push_back(wait_pids(out() / (std::string(name) + ".pid"), 1).at(0));
  ASSERT_EQ(::kill(l->pid(), SIGINT), 0);
  EXPECT_EQ(l->wait(), 130);
  EXPECT_NE(l->err().find("got SIGINT"), std::string::npos) << l->err();
  for (const char* name : {"plant", "executor", "scheduler"})
    EXPECT_NE(log(name).find("got SIGTERM"), std::string::npos) << name;
  expect_gone(all);
}

TEST_F(LauncherTest, SigtermIsForwardedAndExits143) {
  auto l = launch("three.yaml");
  const pid_t plant = wait_pids(out() / "plant.pid", 1).at(0);
  const pid_t sched = wait_pids(out() / "scheduler.pid", 1).at(0);
  ASSERT_EQ(::kill(l->pid(), SIGTERM), 0);
  EXPECT_EQ(l->wait(), 143);
  expect_gone({plant, sched});
}

// FBSCHED_LAUNCH_HANG_STACKS=1: the hung process's stacks from gdb go to its log first (or a
// line that says there are none, where gdb is missing or may not attach).
TEST_F(LauncherTest, HangStacksOfAChildIgnoringSigtermGoToItsLog) {
  ::setenv("FBSCHED_LAUNCH_HANG_STACKS", "1", 1);
  auto l = launch("stubborn.yaml", {"--grace", "0.5"});
  ::unsetenv("FBSCHED_LAUNCH_HANG_STACKS");
  EXPECT_EQ(l->wait(30000ms), 1);
  const std::string server = log("server");
  const bool gdb = std::system("command -v gdb >/dev/null 2>&1") == 0;
  if (gdb && server.find("fbsched-launch: gdb stacks:") != std::string::npos) {
    EXPECT_NE(server.find("nanosleep"), std::string::npos) << server;  // a frame of "wait"
    EXPECT_NE(l->err().find("gdb stacks of component 'server' in "), std::string::npos) << l->err();
  } else {
    EXPECT_NE(server.find("fbsched-launch: no stacks (gdb missing or refused)"), std::string::npos)
        << server;
  }
  const pid_t pid = wait_pids(out() / "server.pid", 1).at(0);
  expect_gone({pid});
}

TEST_F(LauncherTest, ChildIgnoringSigtermIsKilledAfterTheGrace) {
  auto l = launch("stubborn.yaml", {"--grace", "0.5"});
  EXPECT_EQ(l->wait(), 1);
  const pid_t server = wait_pids(out() / "server.pid", 1).at(0);
  const std::string e = l->err();
  EXPECT_NE(e.find("component 'server' (pid " + std::to_string(server) +
                   ") did not stop within 0.5 s of SIGTERM"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("did not stop cleanly"), std::string::npos) << e;
  // Where it was blocked, thread by thread: the server's main thread sleeps in "wait".
  const std::string main_thread = "thread " + std::to_string(server) + " 'fbsched-test-ch': in ";
  const auto at = e.find(main_thread);
  ASSERT_NE(at, std::string::npos) << e;
  const std::string call = e.substr(at + main_thread.size(), 15);
  EXPECT_TRUE(call.rfind("clock_nanosleep", 0) == 0 || call.rfind("nanosleep", 0) == 0) << e;
  EXPECT_NE(log("server").find("of SIGTERM; its threads:\n  " + main_thread), std::string::npos)
      << log("server");
  // The worker sleeps 0.2 s, then the grace runs out. The upper bound only tells a kill
  // from a hang (the server ignores SIGTERM for ever): it is loose for sanitizer builds
  // on a loaded machine, where one run took more than 3 s.
  EXPECT_GE(l->elapsed(), 0.65);
  EXPECT_LT(l->elapsed(), 10.0);
  expect_gone({server});
}

TEST_F(LauncherTest, GrandchildrenDieWithTheirGroup) {
  auto l = launch("grandchild.yaml", {"--grace", "0.5"});
  EXPECT_EQ(l->wait(), 0) << l->err();
  auto pids = wait_pids(out() / "grandchildren.pid", 2);
  ASSERT_EQ(pids.size(), 2u);
  pids.push_back(wait_pids(out() / "server.pid", 1).at(0));
  // Not reaped by the test: the launcher must have reaped them all itself.
  expect_gone(pids, false, 500ms);
}

TEST_F(LauncherTest, TimeoutStopsEverything) {
  auto l = launch("timeout.yaml");
  EXPECT_EQ(l->wait(), 1);
  EXPECT_NE(l->err().find("timeout: the run did not finish within 0.5 s"), std::string::npos)
      << l->err();
  EXPECT_LT(l->elapsed(), 3.0);
  expect_gone(wait_pids(out() / "worker.pid", 1));
}

TEST_F(LauncherTest, TimeoutOptionOverridesTheFile) {
  auto l = launch("three.yaml", {"--timeout", "0.3"});
  EXPECT_EQ(l->wait(), 1);
  EXPECT_NE(l->err().find("within 0.3 s"), std::string::npos) << l->err();
}

TEST_F(LauncherTest, KillingTheLauncherKillsItsChildren) {
  auto l = launch("three.yaml");
  std::vector<pid_t> all;
  for (const char* name : {"plant", "executor", "scheduler"})
    all.push_back(wait_pids(out() / (std::string(name) + ".pid"), 1).at(0));
  ASSERT_EQ(::kill(l->pid(), SIGKILL), 0);
  EXPECT_EQ(l->wait(), 1000 + SIGKILL);
  // PR_SET_PDEATHSIG: the children get SIGKILL; they come to this process to be reaped.
  expect_gone(all, true);
}

TEST_F(LauncherTest, ArgumentsEnvironmentAndCommands) {
  auto l = launch("env.yaml", {"--domain", "42", "--run-id", "t42"});
  ASSERT_EQ(l->wait(), 0) << l->err();
  const auto dump = lines_of(slurp(out() / "dump.txt"));
  ASSERT_EQ(dump.size(), 12u) << slurp(out() / "dump.txt");
  EXPECT_EQ(std::vector<std::string>(dump.begin() + 1, dump.end()),
            (std::vector<std::string>{"dump", (out() / "dump.txt").string(), "--dds-vendor",
                                      "cyclonedds", "--dds-domain", "42", "--id", "dumper",
                                      "--run-id", "t42", "FBSCHED_TEST_VAR=env-42"}));
  // fbsched_args: false, so nothing appended.
  const auto late = lines_of(slurp(out() / "late.txt"));
  ASSERT_EQ(late.size(), 4u);
  EXPECT_EQ(late[2], (out() / "late.txt").string());
  EXPECT_EQ(late[3], "FBSCHED_TEST_VAR=(unset)");
  EXPECT_EQ(log("shell"), "hello from sh\n" + out().string() + "\n");
  EXPECT_GE(l->elapsed(), 0.3);  // `late` has start_delay 0.3
}

TEST_F(LauncherTest, LogKeepsEveryLineOfAFastTalker) {
  auto l = launch("flood.yaml");
  ASSERT_EQ(l->wait(), 0) << l->err();
  const auto lines = lines_of(log("talker"));
  ASSERT_EQ(lines.size(), 100001u);
  EXPECT_EQ(lines[99999], "line 99999 of a long log");
  EXPECT_EQ(lines.back(), "no newline at the end");
  EXPECT_EQ(lines_of(log("stderr")), (std::vector<std::string>{"to stderr"}));
}

TEST_F(LauncherTest, ProgramThatCannotBeExecutedIsReported) {
  const fs::path prog = tmp_.path() / "not-a-program";
  std::ofstream(prog) << "\x7f"
                         "ELF but not really";
  fs::permissions(prog, fs::perms::owner_all);
  const fs::path file = tmp_.path() / "d.yaml";
  std::ofstream(file) << "processes:\n  - {name: server, component: test-child, until: stop, args: "
                         "[pidfile, \"${out}/s.pid\", wait]}\n"
                         "  - {name: broken, command: [./not-a-program], start_delay: 0.2}\n";
  Launcher l(tmp_.path(), {file.string(), "--out", out().string()});
  EXPECT_EQ(l.wait(), 1);
  EXPECT_NE(
      l.err().find("process 'broken': cannot execute " + prog.string() + ": Exec format error"),
      std::string::npos)
      << l.err();
  expect_gone(wait_pids(out() / "s.pid", 1));
}

TEST_F(LauncherTest, SecondSigintSkipsTheGrace) {
  auto l = launch("stubborn.yaml", {"--grace", "20"});
  const pid_t server = wait_pids(out() / "server.pid", 1).at(0);
  ASSERT_EQ(::kill(l->pid(), SIGINT), 0);
  std::this_thread::sleep_for(200ms);
  ASSERT_EQ(::kill(l->pid(), SIGINT), 0);
  EXPECT_EQ(l->wait(5000ms), 130);
  EXPECT_LT(l->elapsed(), 3.0);
  expect_gone({server});
}

TEST_F(LauncherTest, VendorOptionOverridesEveryProcess) {
  auto l = launch("env.yaml", {"--dds-vendor", "fastdds"});
  ASSERT_EQ(l->wait(), 0) << l->err();
  EXPECT_NE(slurp(out() / "dump.txt").find("--dds-vendor\nfastdds\n"), std::string::npos);
}

TEST_F(LauncherTest, DryRunPrintsCommandLinesAndStartsNothing) {
  auto l = launch("normal.yaml", {"--dry-run", "--domain", "42", "--dds-vendor", "fastdds"});
  ASSERT_EQ(l->wait(), 0) << l->err();
  const std::string o = l->out();
  const std::string child = (fs::path(FBSCHED_BIN_DIR) / "fbsched-test-child").string();
  EXPECT_NE(o.find(child + " pidfile " + (out() / "server.pid").string() +
                   " status ready 0 - wait --dds-vendor fastdds "
                   "--dds-domain 42 --id server --run-id r"),  // and the generated run id
            std::string::npos)
      << o;
  EXPECT_NE(o.find("'half way'"), std::string::npos) << o;
  EXPECT_NE(o.find("# server: vendor fastdds (from --dds-vendor), domain 42 (from --domain), "
                   "until stop"),
            std::string::npos)
      << o;
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(LauncherTest, DryRunShowsTheEnvironment) {
  auto l = launch("env.yaml", {"--dry-run"});
  ASSERT_EQ(l->wait(), 0) << l->err();
  EXPECT_NE(l->out().find("env FBSCHED_TEST_VAR=env-0 "), std::string::npos) << l->out();
}

// ---- Bad deployments: one line on stderr, exit 2, nothing started ----------

struct BadCase {
  const char* name;
  const char* yaml;
  const char* pattern;  // regex for the one line after "fbsched-launch: "
};

const BadCase kBad[] = {
    {"UnknownKey", "processes:\n  - name: a\n    component: test-child\n    colour: red\n",
     R"(bad\.yaml:4:5: processes\[0\]\.colour: unknown key \(allowed: .*\))"},
    {"UnknownTopKey", "nmae: x\nprocesses: []\n", R"(bad\.yaml:1:1: nmae: unknown key)"},
    {"WrongType", "domain: seventeen\nprocesses:\n  - {name: a, component: test-child}\n",
     R"(bad\.yaml:1:9: domain: expected an integer)"},
    {"ArgsNotAList", "processes:\n  - name: a\n    component: test-child\n    args: --x\n",
     R"(bad\.yaml:4:11: processes\[0\]\.args: expected a list of strings)"},
    {"MissingProcesses", "name: x\n", R"(bad\.yaml:1:1: processes: missing key)"},
    {"EmptyProcesses", "processes: []\n",
     R"(bad\.yaml:1:12: processes: must list at least one process)"},
    {"MissingName", "processes:\n  - component: test-child\n",
     R"(bad\.yaml:2:5: processes\[0\]\.name: missing key)"},
    {"MissingComponent", "processes:\n  - name: a\n",
     R"(bad\.yaml:2:5: processes\[0\]: missing key 'component' \(or 'command'\))"},
    {"BothComponentAndCommand", "processes:\n  - {name: a, component: test-child, command: [ls]}\n",
     R"(bad\.yaml:2:.*: processes\[0\]\.command: give either 'component' or 'command', not both)"},
    {"DuplicateName",
     "processes:\n  - {name: a, component: test-child}\n  - {name: a, component: test-child}\n",
     R"(bad\.yaml:3:12: processes\[1\]\.name: duplicate process name 'a')"},
    {"UnknownVendor", "vendor: opendds\nprocesses:\n  - {name: a, component: test-child}\n",
     R"(bad\.yaml:1:9: vendor: unknown vendor 'opendds' \(available: fastdds, cyclonedds\))"},
    {"UnknownProcessVendor", "processes:\n  - {name: a, component: test-child, vendor: rti}\n",
     R"(bad\.yaml:2:.*: processes\[0\]\.vendor: unknown vendor 'rti')"},
    {"UnknownVariable",
     "processes:\n  - {name: a, component: test-child, args: [\"${outdir}/x\"]}\n",
     R"(bad\.yaml:2:.*: processes\[0\]\.args\[0\]: unknown variable \$\{outdir\})"},
    {"ScenarioVariableWithoutScenario",
     "processes:\n  - {name: a, component: test-child, args: [\"${scenario}\"]}\n",
     R"(processes\[0\]\.args\[0\]: \$\{scenario\} is used but the deployment names no 'scenario')"},
    {"MissingScenarioFile",
     "scenario: nope.yaml\nprocesses:\n  - {name: a, component: test-child}\n",
     R"(bad\.yaml:1:11: scenario: scenario file .*/nope\.yaml not found)"},
    {"MissingExecutable", "processes:\n  - {name: plant, component: plant-that-is-not-built}\n",
     R"(bad\.yaml:2:.*: processes\[0\]\.component: component 'plant-that-is-not-built': executable .*/fbsched-plant-that-is-not-built not found)"},
    {"MissingCommand", "processes:\n  - {name: a, command: [no-such-program-here]}\n",
     R"(processes\[0\]\.command\[0\]: command 'no-such-program-here' not found on PATH)"},
    {"BadUntil", "processes:\n  - {name: a, component: test-child, until: forever}\n",
     R"(processes\[0\]\.until: 'forever' is not one of: exit, stop)"},
    {"DomainOutOfRange", "domain: 300\nprocesses:\n  - {name: a, component: test-child}\n",
     R"(bad\.yaml:1:9: domain: must lie in 0\.\.232)"},
    {"NegativeDelay", "processes:\n  - {name: a, component: test-child, start_delay: -1}\n",
     R"(processes\[0\]\.start_delay: must be >= 0 seconds)"},
    {"BadTimeout", "timeout: 0\nprocesses:\n  - {name: a, component: test-child}\n",
     R"(bad\.yaml:1:10: timeout: must be > 0)"},
    {"BadProcessName", "processes:\n  - {name: ../a, component: test-child}\n",
     R"(processes\[0\]\.name: '\.\./a' is not a valid process name)"},
    {"MalformedYaml", "processes:\n  - name: [a\n", R"(bad\.yaml:[0-9]+:[0-9]+: malformed YAML)"},
    {"DuplicateKey", "name: a\nname: b\nprocesses:\n  - {name: a, component: test-child}\n",
     R"(bad\.yaml:2:1: name: duplicate key)"},
};

// Names the case in test output instead of dumping its bytes.
void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.name;
}

class BadDeployment : public LauncherTest, public ::testing::WithParamInterface<BadCase> {};

TEST_P(BadDeployment, GivesOneLineErrorAndExit2) {
  const fs::path file = tmp_.path() / "bad.yaml";
  std::ofstream(file) << GetParam().yaml;
  Launcher l(tmp_.path(), {file.string(), "--out", out().string()});
  EXPECT_EQ(l.wait(), 2);
  const auto err = lines_of(l.err());
  ASSERT_EQ(err.size(), 1u) << l.err();
  EXPECT_TRUE(std::regex_search(
      err[0], std::regex(std::string("^fbsched-launch: .*") + GetParam().pattern)))
      << err[0] << "\n  !~ " << GetParam().pattern;
  EXPECT_FALSE(fs::exists(out())) << "nothing may start for a bad deployment";
}

INSTANTIATE_TEST_SUITE_P(Cases, BadDeployment, ::testing::ValuesIn(kBad),
                         [](const auto& c) { return std::string(c.param.name); });

TEST_F(LauncherTest, MissingDeploymentFileExits2) {
  Launcher l(tmp_.path(), {(tmp_.path() / "none.yaml").string()});
  EXPECT_EQ(l.wait(), 2);
  EXPECT_NE(l.err().find("none.yaml: cannot open deployment file"), std::string::npos) << l.err();
}

TEST_F(LauncherTest, BadOptionsExit2WithOneLine) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{},
                                               {"a.yaml", "b.yaml"},
                                               {"a.yaml", "--grace"},
                                               {"a.yaml", "--dds-vendor", "rti"},
                                               {"a.yaml", "--domain", "-1"},
                                               {"a.yaml", "--timeout", "0"},
                                               {"a.yaml", "--frobnicate"}}) {
    Launcher l(tmp_.path(), args);
    EXPECT_EQ(l.wait(), 2) << ::testing::PrintToString(args);
    const std::string err = l.err();
    EXPECT_EQ(err.rfind("fbsched-launch: ", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("(see --help)"), std::string::npos) << err;
  }
}

}  // namespace
}  // namespace fbsched::launch::test
