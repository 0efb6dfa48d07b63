// SPDX-License-Identifier: Apache-2.0
// Multi-host deployments (issue 12): hosts:, host:, --host, and the network configuration
// generated for each host (docs/multi-host.md). In process, nothing is started.
#include <gtest/gtest.h>

#include "fbsched/launch/deployment.hpp"
#include "fbsched/launch/network.hpp"

namespace fbsched::launch {
namespace {

namespace fs = std::filesystem;
const fs::path kBin = FBSCHED_BIN_DIR;
const fs::path kData = FBSCHED_LAUNCH_DATA;

const char* kThreeHosts = R"(name: three
vars: {edge_address: 10.9.0.2}
hosts:
  robot: {address: 10.9.0.1}
  edge: {address: "${edge_address}"}
  ops: {address: 10.9.0.3}
processes:
  - {name: plant, host: robot, component: test-child}
  - {name: executor, host: robot, component: test-child}
  - {name: scheduler, host: edge, component: test-child, until: stop, vendor: cyclonedds}
  - {name: logger, host: ops, component: test-child}
)";

Deployment parse(const std::string& yaml, const Overrides& o = {}) {
  return parse_deployment(yaml, "d.yaml", kData, kBin, o);
}

std::string error_of(const std::string& yaml, const Overrides& o = {}) {
  try {
    (void)parse(yaml, o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Hosts, WithoutHostEverythingRunsHere) {
  const Deployment d = parse(kThreeHosts);
  ASSERT_EQ(d.hosts.size(), 3u);
  EXPECT_EQ(d.hosts[1].name, "edge");
  EXPECT_EQ(d.hosts[1].address, "10.9.0.2");  // variables reach the addresses
  EXPECT_EQ(d.processes.size(), 4u);
  EXPECT_TRUE(d.this_host.empty());
  EXPECT_EQ(d.processes[2].host, "edge");
  Deployment copy = d;
  EXPECT_FALSE(host_network(copy, 0));  // no --host: the loopback configuration stays
}

TEST(Hosts, HostSelectsItsShare) {
  Overrides o;
  o.host = "robot";
  Deployment d = parse(kThreeHosts, o);
  EXPECT_EQ(d.this_host, "robot");
  ASSERT_EQ(d.processes.size(), 2u);
  EXPECT_EQ(d.processes[0].name, "plant");
  EXPECT_EQ(d.processes[1].name, "executor");
  ASSERT_EQ(d.elsewhere.size(), 2u);
  add_watch_process(d, kBin);
  ASSERT_EQ(d.processes.size(), 3u);
  const ProcessSpec& w = d.processes.back();
  EXPECT_EQ(w.name, "watch@robot");
  EXPECT_EQ(w.args, (std::vector<std::string>{"--expect", "plant,executor,logger"}));
  EXPECT_EQ(w.until, Until::stop);  // robot has until: exit processes of its own
}

TEST(Hosts, AServerOnlyHostEndsWithTheRun) {
  Overrides o;
  o.host = "edge";
  Deployment d = parse(kThreeHosts, o);
  add_watch_process(d, kBin);
  ASSERT_EQ(d.processes.size(), 2u);
  EXPECT_EQ(d.processes.back().until, Until::exit);
}

TEST(Hosts, GeneratedConfigurationBindsAndPeers) {
  Overrides o;
  o.host = "edge";
  o.out = "/runs/x";
  Deployment d = parse(kThreeHosts, o);
  const auto n = host_network(d, 0);
  ASSERT_TRUE(n);
  // 2 participants on robot (+1 watch) is the most on one host: 3 + 8 spare = 11.
  EXPECT_EQ(n->cap, 11);
  EXPECT_EQ(participant_cap(d, 5), 16);
  const std::string& c = n->cyclonedds_xml;
  EXPECT_NE(c.find("<NetworkInterface address=\"10.9.0.2\"/>"), std::string::npos);
  EXPECT_NE(c.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  for (const char* a : {"10.9.0.1", "10.9.0.2", "10.9.0.3"})
    EXPECT_NE(c.find(std::string("<Peer address=\"") + a + "\"/>"), std::string::npos) << a;
  EXPECT_NE(c.find("<MaxAutoParticipantIndex>11</MaxAutoParticipantIndex>"), std::string::npos);
  EXPECT_NE(c.find("<MaxMessageSize>1456B</MaxMessageSize>"), std::string::npos);
  // The loopback configuration's repair settings (issue 11), across hosts too.
  EXPECT_NE(c.find("<HeartbeatInterval min=\"1ms\" minsched=\"1ms\" max=\"100ms\">1ms"),
            std::string::npos);
  EXPECT_NE(c.find("<NackDelay>0ms</NackDelay>"), std::string::npos);
  EXPECT_NE(c.find("<WriterLingerDuration>200ms</WriterLingerDuration>"), std::string::npos);
  EXPECT_NE(c.find("<WhcAdaptive>false</WhcAdaptive><WhcHigh>500kB</WhcHigh>"), std::string::npos);
  const std::string& f = n->fastdds_xml;
  EXPECT_NE(f.find("<interfaceWhiteList><address>10.9.0.2</address></interfaceWhiteList>"),
            std::string::npos);
  EXPECT_NE(f.find("<useBuiltinTransports>false</useBuiltinTransports>"), std::string::npos);
  EXPECT_NE(f.find("is_default_profile=\"true\""), std::string::npos);
  EXPECT_NE(f.find("<maxInitialPeersRange>11</maxInitialPeersRange>"), std::string::npos);
  for (const char* a : {"10.9.0.1", "10.9.0.3"})
    EXPECT_NE(f.find(std::string("<locator><udpv4><address>") + a), std::string::npos) << a;
  EXPECT_EQ(n->cyclonedds_file, fs::path("/runs/x/dds/edge.cyclonedds.xml"));
  ASSERT_EQ(d.processes.size(), 1u);
  EXPECT_EQ(d.processes[0].env.at("CYCLONEDDS_URI"), "file:///runs/x/dds/edge.cyclonedds.xml");
  EXPECT_EQ(d.processes[0].env.at("FASTDDS_DEFAULT_PROFILES_FILE"), "/runs/x/dds/edge.fastdds.xml");
}

TEST(Hosts, AProcessOwnConfigurationWins) {
  std::string yaml = kThreeHosts;
  yaml += "  - {name: probe, host: edge, component: test-child, env: {CYCLONEDDS_URI: mine}}\n";
  Overrides o;
  o.host = "edge";
  Deployment d = parse(yaml, o);
  (void)host_network(d, 0);
  EXPECT_EQ(d.processes[1].env.at("CYCLONEDDS_URI"), "mine");
}

// Issue 10 across hosts: every host's launcher of one run names the same run (the
// DDS partition), with no id passed between them, and an executor is bound to the
// schedulers of every host.
TEST(Hosts, EveryHostsLauncherNamesTheSameRun) {
  const char* yaml = R"(name: split
hosts:
  robot: {address: 10.9.0.1}
  edge: {address: 10.9.0.2}
processes:
  - {name: executor, host: robot, component: executor}
  - {name: scheduler, host: edge, component: scheduler, until: stop}
)";
  ::unsetenv("FBSCHED_RUN_ID");
  std::vector<std::string> ids;
  for (const char* host : {"robot", "edge"}) {
    Overrides o;
    o.host = host;
    Deployment d = parse(yaml, o);
    assign_run_id(d, o);
    EXPECT_EQ(d.run_id_from, "deployment");
    ids.push_back(d.run_id);
    if (d.this_host == "robot") {
      const auto argv = command_line(d, d.processes[0]);
      EXPECT_EQ(std::vector<std::string>(argv.end() - 4, argv.end()),
                (std::vector<std::string>{"--run-id", d.run_id, "--scheduler-id", "scheduler"}));
    }
  }
  EXPECT_EQ(ids[0], ids[1]);
  ASSERT_EQ(ids[0].size(), 13u);
  EXPECT_EQ(ids[0][0], 'h');
  // Another domain is another run; --run-id still decides.
  Overrides o;
  o.host = "robot";
  o.domain = 7;
  Deployment d = parse(yaml, o);
  assign_run_id(d, o);
  EXPECT_NE(d.run_id, ids[0]);
  o.run_id = "mine";
  assign_run_id(d, o);
  EXPECT_EQ(d.run_id, "mine");
  // Without --host a launch is a run of its own.
  Deployment local = parse(yaml);
  assign_run_id(local, {});
  EXPECT_EQ(local.run_id_from, "generated");
}

TEST(Hosts, ErrorsNameTheKey) {
  EXPECT_EQ(error_of("hosts: {a: {address: 10.0.0.1}}\nprocesses:\n  - {name: p, component: "
                     "test-child}\n"),
            "d.yaml:3:5: processes[0]: missing key 'host' (the deployment declares hosts:, so "
            "each process names one)");
  EXPECT_NE(error_of("hosts: {a: {address: 10.0.0.1}}\nprocesses:\n  - {name: p, host: b, "
                     "component: test-child}\n")
                .find("processes[0].host: unknown host 'b' (hosts: a)"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: {a: {address: 10.0.0.300}}\nprocesses:\n  - {name: p, host: a, "
                     "component: test-child}\n")
                .find("hosts.a.address: '10.0.0.300' is not an IPv4 address"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: {a: {address: 10.0.0.1}, b: {address: 10.0.0.1}}\nprocesses:\n  - "
                     "{name: p, host: a, component: test-child}\n")
                .find("is given to two hosts"),
            std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {name: p, host: a, component: test-child}\n")
                .find("the deployment has no hosts:"),
            std::string::npos);
  Overrides o;
  o.host = "mars";
  EXPECT_NE(error_of(kThreeHosts, o).find("--host mars: unknown host (hosts: robot, edge, ops)"),
            std::string::npos);
  o.host = "x";
  EXPECT_NE(error_of("processes:\n  - {name: p, component: test-child}\n", o)
                .find("--host x: the deployment declares no hosts:"),
            std::string::npos);
}

}  // namespace
}  // namespace fbsched::launch
