// SPDX-License-Identifier: Apache-2.0
// Vendor selection, QoS profile loading and bad input: what a user gets wrong
// must fail with a clear message and (for programs) a non-zero exit.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fbsched/transport/transport.hpp>
#include <filesystem>
#include <fstream>

#include "child_process.hpp"

namespace tr = fbsched::transport;
using namespace std::chrono_literals;

namespace {

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr)
      setenv(name, value, 1);
    else
      unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const tr::TransportError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(VendorSelection, FollowsFlagThenEnvironmentThenDeploymentThenDefault) {
  const auto vendors = tr::available_vendors();
  ASSERT_FALSE(vendors.empty());
  const std::string a = vendors.front(), b = vendors.back();
  {
    ScopedEnv env("FBSCHED_DDS_VENDOR", b.c_str());
    auto c = tr::select_vendor(a, b);
    EXPECT_EQ(c.vendor, a);
    EXPECT_EQ(c.source, tr::VendorSource::command_line);
    c = tr::select_vendor(std::nullopt, a);
    EXPECT_EQ(c.vendor, b);
    EXPECT_EQ(c.source, tr::VendorSource::environment);
  }
  {
    ScopedEnv env("FBSCHED_DDS_VENDOR", nullptr);
    auto c = tr::select_vendor("", b);
    EXPECT_EQ(c.vendor, b);
    EXPECT_EQ(c.source, tr::VendorSource::deployment);
    c = tr::select_vendor(std::nullopt, std::nullopt);
    EXPECT_EQ(c.vendor, tr::default_vendor());
    EXPECT_EQ(c.source, tr::VendorSource::build_default);
  }
}

TEST(VendorSelection, UnknownVendorListsTheAvailableOnes) {
  ScopedEnv env("FBSCHED_DDS_VENDOR", nullptr);
  const std::string msg = what_of([] { (void)tr::select_vendor("opensplice", std::nullopt); });
  EXPECT_NE(msg.find("unknown or unavailable DDS vendor 'opensplice' (from --dds-vendor)"),
            std::string::npos)
      << msg;
  for (const auto& v : tr::available_vendors()) EXPECT_NE(msg.find(v), std::string::npos) << msg;
}

TEST(TransportArgs, AreExtractedAndTheRestIsKept) {
  std::vector<std::string> args = {"run",        "--dds-vendor", "x",      "--dds-domain=7",
                                   "--qos-file", "q.yaml",       "--seed", "3"};
  const auto t = tr::extract_transport_args(args);
  EXPECT_EQ(t.vendor, "x");
  EXPECT_EQ(t.domain_id, 7u);
  EXPECT_EQ(t.qos_file, "q.yaml");
  EXPECT_EQ(args, (std::vector<std::string>{"run", "--seed", "3"}));
  std::vector<std::string> bad = {"--dds-domain", "300"};
  EXPECT_NE(what_of([&] { tr::extract_transport_args(bad); }).find("bad DDS domain id '300'"),
            std::string::npos);
  std::vector<std::string> missing = {"--dds-vendor"};
  EXPECT_NE(what_of([&] { tr::extract_transport_args(missing); }).find("needs a value"),
            std::string::npos);
}

TEST(QosLibrary, BuiltinProfilesMatchTheDocumentedDesign) {
  auto lib = tr::QosLibrary::builtin();
  const auto& cmd = lib->for_topic(tr::topics::period_command);
  EXPECT_EQ(cmd.reliability, tr::Reliability::reliable);
  EXPECT_EQ(cmd.durability, tr::Durability::transient_local);
  EXPECT_EQ(cmd.history, tr::History::keep_last);
  EXPECT_EQ(cmd.depth, 1);
  EXPECT_EQ(cmd.liveliness_lease, 1s);
  EXPECT_EQ(lib->profile("heartbeat").deadline, 1s);
  EXPECT_EQ(lib->for_topic(tr::topics::plant_output).history, tr::History::keep_all);
  // Readers keep all; writers keep the last 64 (lockstep) or 256 (traces): a stuck reader
  // cannot block them (docs/topics.md, "Slow and stuck readers").
  EXPECT_EQ(lib->for_topic(tr::topics::plant_output).writer_depth, 64);
  EXPECT_EQ(lib->for_topic(tr::topics::job_events).writer_depth, 256);
  EXPECT_EQ(lib->for_topic(tr::topics::plant_output).max_samples, 0);
  for (auto t :
       {tr::topics::plant_sample_request, tr::topics::plant_output, tr::topics::actuator_command,
        tr::topics::utilisation_report, tr::topics::period_command,
        tr::topics::true_execution_times, tr::topics::job_statistics, tr::topics::component_status,
        tr::topics::heartbeat, tr::topics::time_control, tr::topics::plant_trace,
        tr::topics::invocation_record, tr::topics::job_events}) {
    EXPECT_NO_THROW((void)lib->for_topic(t)) << t;
  }
}

TEST(QosLibrary, UnknownProfileNameListsTheAvailableOnes) {
  const std::string msg = what_of([] { (void)tr::QosLibrary::builtin()->profile("fastest"); });
  EXPECT_NE(msg.find("unknown QoS profile 'fastest' (available: command, command_realtime"),
            std::string::npos)
      << msg;
}

TEST(QosLibrary, ErrorsNameOriginLineAndKey) {
  auto msg = what_of(
      [] { tr::QosLibrary::parse("profiles:\n  a:\n    reliability: sometimes\n", "my.yaml"); });
  EXPECT_NE(msg.find("my.yaml:3: profiles.a.reliability: unknown value 'sometimes'"),
            std::string::npos)
      << msg;
  msg = what_of(
      [] { tr::QosLibrary::parse("profiles:\n  a:\n    deadline: 5 parsecs\n", "my.yaml"); });
  EXPECT_NE(msg.find("my.yaml:3: profiles.a.deadline: bad duration"), std::string::npos) << msg;
  msg = what_of(
      [] { tr::QosLibrary::parse("profiles:\n  a:\n    histroy: {depth: 1}\n", "my.yaml"); });
  EXPECT_NE(msg.find("profiles.a.histroy: unknown key"), std::string::npos) << msg;
  msg = what_of([] { tr::QosLibrary::parse("profiles:\n  a: {}\ntopics:\n  t: b\n", "my.yaml"); });
  EXPECT_NE(msg.find("my.yaml:4: topics.t: unknown QoS profile 'b'"), std::string::npos) << msg;
  msg = what_of([] { tr::QosLibrary::parse("profiles: [unclosed\n", "my.yaml"); });
  EXPECT_NE(msg.find("my.yaml:"), std::string::npos) << msg;
}

TEST(QosLibrary, DurationsParse) {
  EXPECT_EQ(tr::parse_duration("250us"), 250us);
  EXPECT_EQ(tr::parse_duration("1.5s"), 1500ms);
  EXPECT_EQ(tr::parse_duration("infinite"), tr::kInfinite);
  EXPECT_THROW(tr::parse_duration("-1s"), std::invalid_argument);
  EXPECT_THROW(tr::parse_duration("10"), std::invalid_argument);
  // Issue 11 (fuzzing): numbers that would overflow integer nanoseconds.
  EXPECT_THROW(tr::parse_duration("infs"), std::invalid_argument);
  EXPECT_THROW(tr::parse_duration("nanms"), std::invalid_argument);
  EXPECT_THROW(tr::parse_duration("1e300s"), std::invalid_argument);
  EXPECT_EQ(tr::parse_duration("31536000s"), std::chrono::seconds(31536000));  // one year
  EXPECT_THROW(tr::parse_duration("31536001s"), std::invalid_argument);
}

// ---- programs given bad input exit non-zero with a clear message ----

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() / ("fbsched-badinput-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string file(const std::string& name, const std::string& content) {
    const auto p = dir_ / name;
    std::ofstream(p) << content;
    return p.string();
  }
  // Runs the peer's "check" role; returns (exit code, all output).
  std::pair<int, std::string> run(std::vector<std::string> args,
                                  std::vector<std::string> env = {}) {
    std::vector<std::string> argv = {FBSCHED_TEST_PEER, "--dds-domain", domain(), "--role",
                                     "check",           "--topic",      "x"};
    argv.insert(argv.end(), args.begin(), args.end());
    fbsched::test::ChildProcess child(argv, env, /*merge_stderr=*/true);
    while (child.read_line(20s)) {
    }
    const auto code = child.wait_exit(20s);
    return {code.value_or(-1), child.transcript()};
  }
  static std::string domain() {
    const char* d = std::getenv("FBSCHED_TEST_DOMAIN");
    return d != nullptr ? d : "69";
  }
  std::filesystem::path dir_;
};

TEST_F(BadInput, UnknownVendorOnTheCommandLine) {
  auto [code, out] = run({"--dds-vendor", "opensplice"});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(
      out.find("unknown or unavailable DDS vendor 'opensplice' (from --dds-vendor); available: "),
      std::string::npos)
      << out;
}

TEST_F(BadInput, UnknownVendorInTheEnvironment) {
  auto [code, out] = run({}, {"FBSCHED_DDS_VENDOR=rti"});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("'rti' (from FBSCHED_DDS_VENDOR)"), std::string::npos) << out;
}

TEST_F(BadInput, UnknownQosProfileName) {
  auto [code, out] = run({"--qos-profile", "fastest"});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("unknown QoS profile 'fastest' (available: "), std::string::npos) << out;
}

TEST_F(BadInput, MalformedQosFile) {
  const auto path = file("bad-qos.yaml", "profiles:\n  x:\n    durability: forever\n");
  auto [code, out] = run({"--qos-file", path});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find(path + ":3: profiles.x.durability: unknown value 'forever'"),
            std::string::npos)
      << out;
}

TEST_F(BadInput, BadDomainId) {
  auto [code, out] = run({"--dds-domain", "999"});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("bad DDS domain id '999'"), std::string::npos) << out;
}

TEST_F(BadInput, MalformedFastDdsXml) {
  const auto vendors = tr::available_vendors();
  if (std::find(vendors.begin(), vendors.end(), "fastdds") == vendors.end())
    GTEST_SKIP() << "fastdds not built";
  const auto path = file("bad-fast.xml", "<dds><profiles><participant profile_name=\"p\"><rtps>\n");
  auto [code, out] = run({"--dds-vendor", "fastdds"}, {"FASTRTPS_DEFAULT_PROFILES_FILE=" + path});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("Fast DDS could not load the XML profiles in FASTRTPS_DEFAULT_PROFILES_FILE=" +
                     path),
            std::string::npos)
      << out;
}

TEST_F(BadInput, MalformedCycloneDdsXml) {
  const auto vendors = tr::available_vendors();
  if (std::find(vendors.begin(), vendors.end(), "cyclonedds") == vendors.end())
    GTEST_SKIP() << "cyclonedds not built";
  const auto path = file("bad-cyclone.xml", "<CycloneDDS><Domain><General><Interfaces>\n");
  auto [code, out] = run({"--dds-vendor", "cyclonedds"}, {"CYCLONEDDS_URI=file://" + path});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("Cyclone DDS could not create a participant"), std::string::npos) << out;
  EXPECT_NE(out.find("CYCLONEDDS_URI=file://" + path), std::string::npos) << out;
}

TEST_F(BadInput, GoodInputSucceeds) {
  for (const auto& v : tr::available_vendors()) {
    auto [code, out] = run({"--dds-vendor", v});
    EXPECT_EQ(code, 0) << out;
    EXPECT_NE(out.find("DDS vendor: " + v + " (from --dds-vendor)"), std::string::npos) << out;
  }
}

}  // namespace
