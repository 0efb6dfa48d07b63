// SPDX-License-Identifier: Apache-2.0
// Deployment parsing and validation, in process (no children started).
#include "fbsched/launch/deployment.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdlib>

namespace fbsched::launch {
namespace {

namespace fs = std::filesystem;
const fs::path kBin = FBSCHED_BIN_DIR;
const fs::path kData = FBSCHED_LAUNCH_DATA;

Deployment parse(const std::string& yaml, const Overrides& o = {}) {
  return parse_deployment(yaml, "d.yaml", kData, kBin, o);
}

TEST(Deployment, DefaultsAreFilledIn) {
  const Deployment d = parse("processes:\n  - name: a\n    component: test-child\n");
  EXPECT_EQ(d.name, "d");  // the file's stem
  EXPECT_EQ(d.vendor, "fastdds");
  EXPECT_EQ(d.domain, 0);
  EXPECT_EQ(d.out, fs::absolute("results/d").lexically_normal());
  EXPECT_TRUE(d.summary.empty());
  EXPECT_FALSE(d.timeout);
  ASSERT_EQ(d.processes.size(), 1u);
  const ProcessSpec& p = d.processes[0];
  EXPECT_EQ(p.executable, (kBin / "fbsched-test-child").string());
  EXPECT_EQ(p.until, Until::exit);
  EXPECT_EQ(p.vendor, "fastdds");
  EXPECT_TRUE(p.fbsched_args);
  EXPECT_EQ(p.line, 2);
}

TEST(Deployment, VariablesAreSubstituted) {
  const Deployment d = parse(R"(
name: demo
domain: 17
scenario: normal.yaml
out: /runs/fbsched-${name}-${domain}
summary: ${out}/summary.json
processes:
  - name: s
    component: test-child
    args: [--scenario, "${scenario}", "${deployment_dir}", "$${literal}", "${name}x"]
    env: {A: "${out}"}
)");
  EXPECT_EQ(d.scenario, kData / "normal.yaml");
  EXPECT_EQ(d.out, fs::path("/runs/fbsched-demo-17"));
  EXPECT_EQ(d.summary, fs::path("/runs/fbsched-demo-17/summary.json"));
  EXPECT_EQ(d.processes[0].args,
            (std::vector<std::string>{"--scenario", (kData / "normal.yaml").string(),
                                      kData.string(), "${literal}", "demox"}));
  EXPECT_EQ(d.processes[0].env.at("A"), "/runs/fbsched-demo-17");
}

TEST(Deployment, OverridesWinAndReachTheVariables) {
  Overrides o;
  o.domain = 5;
  o.vendor = "cyclonedds";
  o.out = "/runs/elsewhere";
  o.timeout = 9.0;
  const Deployment d = parse(R"(
vendor: fastdds
domain: 17
out: x
timeout: 100
processes:
  - {name: a, component: test-child, vendor: fastdds, args: ["${domain}", "${out}"]}
)",
                             o);
  EXPECT_EQ(d.domain, 5);
  EXPECT_EQ(d.out, fs::path("/runs/elsewhere"));
  EXPECT_EQ(d.timeout, 9.0);
  EXPECT_EQ(d.processes[0].vendor, "cyclonedds");
  EXPECT_EQ(d.processes[0].args, (std::vector<std::string>{"5", "/runs/elsewhere"}));
}

TEST(Deployment, ProcessVendorOverridesTheDefault) {
  const Deployment d = parse(R"(
vendor: fastdds
processes:
  - {name: a, component: test-child, vendor: cyclonedds}
  - {name: b, component: test-child}
)");
  EXPECT_EQ(d.processes[0].vendor, "cyclonedds");
  EXPECT_EQ(d.processes[1].vendor, "fastdds");
}

TEST(Deployment, CommandLineAppendsTheFbschedArguments) {
  const Deployment d = parse(R"(
domain: 3
processes:
  - {name: sched, component: test-child, vendor: cyclonedds, args: [--policy, ffs], until: stop, start_delay: 0.5}
  - {name: tool, command: [sh, -c, "true"]}
  - {name: tool2, command: [sh], fbsched_args: true}
)");
  EXPECT_EQ(command_line(d, d.processes[0]),
            (std::vector<std::string>{(kBin / "fbsched-test-child").string(), "--policy", "ffs",
                                      "--dds-vendor", "cyclonedds", "--dds-domain", "3", "--id",
                                      "sched"}));
  EXPECT_EQ(d.processes[0].until, Until::stop);
  EXPECT_DOUBLE_EQ(d.processes[0].start_delay, 0.5);
  EXPECT_EQ(command_line(d, d.processes[1]), (std::vector<std::string>{"sh", "-c", "true"}));
  EXPECT_EQ(command_line(d, d.processes[2]),
            (std::vector<std::string>{"sh", "--dds-vendor", "fastdds", "--dds-domain", "3", "--id",
                                      "tool2"}));
  EXPECT_EQ(log_file(d, d.processes[0]), d.out / "logs" / "sched.log");
}

TEST(Deployment, RelativeCommandPathsAreResolvedAgainstTheDeployment) {
  // kData holds no executable, so point at the bin dir relative to it.
  const std::string rel = fs::relative(kBin / "fbsched-test-child", kData).string();
  const Deployment d = parse("processes:\n  - {name: a, command: [\"" + rel + "\"]}\n");
  EXPECT_EQ(d.processes[0].executable, (kBin / "fbsched-test-child").lexically_normal().string());
}

TEST(Deployment, ErrorsNameFileLineAndKey) {
  try {
    (void)parse("processes:\n  - name: a\n    component: test-child\n    until: later\n");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "d.yaml:4:12: processes[0].until: 'later' is not one of: exit, stop");
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.key(), "processes[0].until");
  }
}

TEST(Deployment, SharedMemoryWithCycloneRunsRoudiFirstAndGivesEveryComponentTheTransport) {
  if (std::system("command -v iox-roudi > /dev/null") != 0) GTEST_SKIP() << "no iox-roudi";
  const Deployment d = parse(R"(
vendor: cyclonedds
transport: shm
processes:
  - {name: a, component: test-child}
  - {name: b, component: test-child, vendor: fastdds}
  - {name: c, component: test-child, env: {FBSCHED_DDS_TRANSPORT: udp}}
  - {name: d, command: [true]}
)");
  EXPECT_EQ(d.transport, "shm");
  EXPECT_TRUE(d.roudi);
  EXPECT_TRUE(d.fastdds_shm);
  ASSERT_EQ(d.processes.size(), 5u);
  const ProcessSpec& r = d.processes[0];
  EXPECT_EQ(r.name, kRoudiName);
  EXPECT_EQ(r.executable, "iox-roudi");
  EXPECT_EQ(r.until, Until::stop);
  EXPECT_TRUE(r.stop_last);
  EXPECT_EQ(r.ready_line, "RouDi is ready for clients");
  EXPECT_FALSE(r.fbsched_args);
  EXPECT_EQ(d.processes[1].env.at("FBSCHED_DDS_TRANSPORT"), "shm");
  EXPECT_EQ(d.processes[2].env.at("FBSCHED_DDS_TRANSPORT"), "shm");
  EXPECT_EQ(d.processes[3].env.at("FBSCHED_DDS_TRANSPORT"), "udp") << "its own env: wins";
  EXPECT_EQ(d.processes[4].env.count("FBSCHED_DDS_TRANSPORT"), 0u) << "a command is its own";
}

TEST(Deployment, SharedMemoryWithFastDdsOnlyNeedsNoRoudiAndUdpIsTheDefault) {
  Overrides o;
  o.transport = "shm";
  const Deployment d =
      parse("vendor: fastdds\nprocesses:\n  - {name: a, component: test-child}\n", o);
  EXPECT_EQ(d.transport, "shm");
  EXPECT_FALSE(d.roudi);
  EXPECT_TRUE(d.fastdds_shm);
  ASSERT_EQ(d.processes.size(), 1u);
  EXPECT_EQ(d.processes[0].env.at("FBSCHED_DDS_TRANSPORT"), "shm");

  const Deployment u = parse("processes:\n  - {name: a, component: test-child}\n");
  EXPECT_EQ(u.transport, "udp");
  EXPECT_FALSE(u.roudi);
  EXPECT_EQ(u.processes[0].env.count("FBSCHED_DDS_TRANSPORT"), 0u);
}

TEST(Deployment, AnUnknownTransportIsAnErrorNamingTheKey) {
  try {
    (void)parse("transport: tcp\nprocesses:\n  - {name: a, component: test-child}\n");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "d.yaml:1:12: transport: 'tcp' is not one of: udp, shm");
  }
}

TEST(Deployment, RestartPolicyIsReadAndDefaultsToNeverAndRequired) {
  const Deployment d = parse(R"(
processes:
  - {name: a, component: test-child}
  - {name: b, component: test-child, restart: on-failure, restart_limit: 5, restart_backoff: 0.25, required: false}
)");
  EXPECT_EQ(d.processes[0].restart, Restart::never);
  EXPECT_TRUE(d.processes[0].required);
  EXPECT_EQ(d.processes[0].restart_limit, 3);
  EXPECT_DOUBLE_EQ(d.processes[0].restart_backoff, 0.5);
  EXPECT_EQ(d.processes[1].restart, Restart::on_failure);
  EXPECT_EQ(d.processes[1].restart_limit, 5);
  EXPECT_DOUBLE_EQ(d.processes[1].restart_backoff, 0.25);
  EXPECT_FALSE(d.processes[1].required);
}

TEST(Deployment, BadRestartPoliciesNameTheirKey) {
  const auto error = [](const std::string& entry) {
    try {
      (void)parse("processes:\n  - {name: a, component: test-child, " + entry + "}\n");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("restart: always"),
            "d.yaml:2:47: processes[0].restart: 'always' is not one of: never, on-failure");
  EXPECT_EQ(
      error("restart: on-failure, restart_limit: 1.5"),
      "d.yaml:2:74: processes[0].restart_limit: must be a whole number in [0, 1000], got 1.5");
  EXPECT_EQ(error("restart: on-failure, restart_backoff: 31"),
            "d.yaml:2:76: processes[0].restart_backoff: must be in [0, 30] seconds, got 31");
  EXPECT_EQ(error("restart_limit: 2"),
            "d.yaml:2:53: processes[0].restart_limit: has no effect without 'restart: on-failure'");
  EXPECT_EQ(error("required: maybe"), "d.yaml:2:48: processes[0].required: expected true or false");
}

TEST(Deployment, OutMayNotUseALaterVariable) {
  EXPECT_THROW((void)parse("out: ${out}/x\nprocesses:\n  - {name: a, component: test-child}\n"),
               ConfigError);
}

TEST(Deployment, ShippedTestDeploymentsLoad) {
  for (const char* f :
       {"normal.yaml", "three.yaml", "fail.yaml", "stubborn.yaml", "grandchild.yaml",
        "timeout.yaml", "env.yaml", "crash.yaml", "server_fails.yaml", "flood.yaml"}) {
    EXPECT_NO_THROW((void)load_deployment(kData / f, kBin)) << f;
  }
}

TEST(ShellQuote, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(shell_quote("--domain"), "--domain");
  EXPECT_EQ(shell_quote("/a/b.yaml"), "/a/b.yaml");
  EXPECT_EQ(shell_quote("half way"), "'half way'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote(""), "''");
}

// Issue 10: an executor is bound to the deployment's schedulers, and every
// component gets the run id once assign_run_id() gave the deployment one.
TEST(Deployment, AnExecutorIsBoundToTheDeploymentsSchedulers) {
  Deployment d = parse(R"(
processes:
  - {name: scheduler, component: scheduler, until: stop}
  - {name: standby, component: scheduler, until: stop, args: [--standby]}
  - {name: executor, component: executor}
  - {name: pinned, component: executor, args: [--scheduler-id, standby]}
)");
  Overrides o;
  o.run_id = "t1";
  assign_run_id(d, o);
  EXPECT_EQ(d.run_id_from, "--run-id");
  EXPECT_EQ(command_line(d, d.processes[2]),
            (std::vector<std::string>{(kBin / "fbsched-executor").string(), "--dds-vendor",
                                      "fastdds", "--dds-domain", "0", "--id", "executor",
                                      "--run-id", "t1", "--scheduler-id", "scheduler,standby"}));
  EXPECT_EQ(command_line(d, d.processes[3]).back(), "t1");  // its own --scheduler-id stays alone
  o.run_id = "no spaces";
  EXPECT_THROW(assign_run_id(d, o), ConfigError);
  o.run_id.reset();
  ::unsetenv("FBSCHED_RUN_ID");
  assign_run_id(d, o);
  EXPECT_EQ(d.run_id_from, "generated");
  EXPECT_EQ(d.run_id.size(), 13u);
}

}  // namespace
}  // namespace fbsched::launch
