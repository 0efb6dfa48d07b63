// SPDX-License-Identifier: Apache-2.0
// Policy plug-ins: loading, the ABI checks and their one-line errors, and a
// plug-in's policy driving a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "fbsched/config/scenario.hpp"
#include "fbsched/nodes/policies.hpp"
#include "fbsched/plugin/loader.hpp"
#include "fbsched/sim/simulate.hpp"
#include "fbsched/version.hpp"

namespace {

namespace fs = std::filesystem;
using fbsched::plugin::PluginError;

fbsched::config::Scenario paper() {
  return fbsched::config::load_scenario(fs::path(FBSCHED_SOURCE_DIR) /
                                        "deploy/scenarios/paper.yaml");
}

// The message load_policy_plugin(file) throws (empty if it loads).
std::string load_error(const fs::path& file) {
  try {
    (void)fbsched::plugin::load_policy_plugin(file);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

}  // namespace

TEST(Plugin, TheExampleLoadsWithItsNameAndDescription) {
  const auto p = fbsched::plugin::load_policy_plugin(FBSCHED_EXAMPLE_PLUGIN);

  EXPECT_EQ(p.name, "load-ratio");
  EXPECT_NE(p.description.find("U_measured / U_R"), std::string::npos) << p.description;
  fbsched::sched::PolicySpec spec;
  spec.h_max = {0.007};
  const auto policy = p.factory(spec);
  EXPECT_EQ(policy->name(), "load-ratio");
  const double periods[] = {0.004};
  double next[] = {0.0};
  fbsched::sched::Observation obs;
  obs.measured_utilisation = 0.935;  // 1.1 U_R
  obs.periods = periods;
  policy->decide(obs, next);
  EXPECT_EQ(next[0], std::min(0.007, std::clamp(0.935 / 0.85, 0.5, 1.5) * 0.004));
}

TEST(Plugin, AScenarioNamingAPluginRunsItsPolicyAtEveryInvocation) {
  auto base = paper();
  auto sc = fbsched::config::parse_scenario(
      [&] {
        std::ifstream in(fs::path(FBSCHED_SOURCE_DIR) / "deploy/scenarios/paper.yaml");
        std::string text((std::istreambuf_iterator<char>(in)), {});
        // Replace the scheduler block's policy line by the plug-in.
        const auto at = text.find("  policy: ffs");
        return text.replace(at, text.find('\n', at) - at,
                            "  policy: {plugin: " + std::string(FBSCHED_EXAMPLE_PLUGIN) + "}");
      }(),
      "plugin.yaml", fs::path(FBSCHED_SOURCE_DIR) / "deploy/scenarios");
  EXPECT_EQ(sc.scheduler.policy.name, "");
  EXPECT_EQ(sc.scheduler.policy_plugin, fs::path(FBSCHED_EXAMPLE_PLUGIN));

  const auto reg = fbsched::nodes::policy_registry(sc);
  ASSERT_EQ(sc.scheduler.policy.name, "load-ratio");
  const auto run = fbsched::sim::simulate(sc, reg, {false});

  EXPECT_EQ(run.summary.policy, "load-ratio");
  ASSERT_EQ(run.invocations.size(), 200u);
  std::vector<double> h{base.tasks[0].period, base.tasks[1].period};
  for (const auto& inv : run.invocations) {
    const double eta = std::clamp(inv.measured_utilisation / 0.85, 0.5, 1.5);
    for (std::size_t i = 0; i < 2; ++i) {
      h[i] = std::min(0.007, eta * h[i]);
      ASSERT_EQ(inv.periods[i], h[i]) << "invocation " << inv.seq << " task " << i;
    }
  }
  // Not the built-in fuzzy scheduler's run.
  const auto ffs = fbsched::sim::simulate(base, reg, {false});
  EXPECT_NE(run.summary.mean_error, ffs.summary.mean_error);
}

TEST(Plugin, TheCommandLineOverrideSelectsThePluginAndAPolicyNameStillWins) {
  auto sc = paper();
  fbsched::config::RunOverrides o;
  o.policy_plugin = FBSCHED_EXAMPLE_PLUGIN;
  fbsched::config::apply(sc, o);
  auto reg = fbsched::nodes::policy_registry(sc);
  EXPECT_EQ(sc.scheduler.policy.name, "load-ratio");
  EXPECT_TRUE(reg.contains("load-ratio"));

  auto sc2 = paper();
  o.policy = "ideal";
  fbsched::config::apply(sc2, o);
  reg = fbsched::nodes::policy_registry(sc2);  // the same file again: harmless
  EXPECT_EQ(sc2.scheduler.policy.name, "ideal");
  EXPECT_TRUE(reg.contains("load-ratio"));
}

TEST(Plugin, AMissingFileIsOneLineNamingIt) {
  const std::string e = load_error("/nonexistent/libpolicy.so");
  EXPECT_EQ(e, "/nonexistent/libpolicy.so: no such policy plug-in file");
}

TEST(Plugin, AFileThatIsNoSharedLibraryIsRefusedNamingIt) {
  const fs::path f = fs::temp_directory_path() / "fbsched-not-a-plugin.so";
  std::ofstream(f) << "not an ELF file\n";
  const std::string e = load_error(f);
  fs::remove(f);
  EXPECT_TRUE(starts_with(e, f.string() + ": cannot load policy plug-in: ")) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(Plugin, ALibraryWithoutTheSymbolIsRefused) {
  EXPECT_EQ(load_error(FBSCHED_BAD_PLUGIN_5),
            std::string(FBSCHED_BAD_PLUGIN_5) +
                ": not a policy plug-in (no symbol fbsched_policy_plugin; define it with "
                "FBSCHED_POLICY_PLUGIN)");
}

TEST(Plugin, AnotherAbiIsRefusedBeforeAnythingElseIsRead) {
  EXPECT_EQ(load_error(FBSCHED_BAD_PLUGIN_1),
            std::string(FBSCHED_BAD_PLUGIN_1) +
                ": policy plug-in ABI 99, this fbsched loads ABI 1 (rebuild it against fbsched " +
                std::string(fbsched::kVersion) + ")");
}

TEST(Plugin, AnotherMinorVersionIsRefused) {
  EXPECT_EQ(load_error(FBSCHED_BAD_PLUGIN_2),
            std::string(FBSCHED_BAD_PLUGIN_2) +
                ": policy plug-in built against fbsched 0.1.4, this is fbsched " +
                std::string(fbsched::kVersion) + " (rebuild it against fbsched " +
                std::string(fbsched::kVersion) + ")");
}

TEST(Plugin, APolicyNameThatClashesWithABuiltInIsRefused) {
  auto reg = fbsched::nodes::policy_registry();
  try {
    (void)fbsched::plugin::add_policy_plugin(reg, FBSCHED_BAD_PLUGIN_3);
    FAIL() << "no error";
  } catch (const PluginError& e) {
    EXPECT_EQ(std::string(e.what()),
              std::string(FBSCHED_BAD_PLUGIN_3) +
                  ": policy plug-in 'ffs' has the name of a policy this fbsched already has");
  }
}

TEST(Plugin, AConstructorErrorIsAPolicyErrorNamingTheFile) {
  auto reg = fbsched::nodes::policy_registry();
  EXPECT_EQ(fbsched::plugin::add_policy_plugin(reg, FBSCHED_BAD_PLUGIN_4), "keep");
  fbsched::sched::PolicySpec spec;
  spec.name = "keep";
  spec.u_ref = 0.8;
  EXPECT_EQ(reg.create(spec)->name(), "keep");
  spec.u_ref = 0.95;
  try {
    (void)reg.create(spec);
    FAIL() << "no error";
  } catch (const fbsched::sched::PolicyError& e) {
    EXPECT_EQ(std::string(e.what()),
              std::string(FBSCHED_BAD_PLUGIN_4) + ": policy 'keep': U_R above 0.9 is refused");
  }
}

TEST(Plugin, TheScenarioKeyTakesOnlyAPluginFile) {
  const auto parse = [](const std::string& policy) {
    std::ifstream in(fs::path(FBSCHED_SOURCE_DIR) / "deploy/scenarios/paper.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto at = text.find("  policy: ffs");
    text.replace(at, text.find('\n', at) - at, "  policy: " + policy);
    try {
      (void)fbsched::config::parse_scenario(text, "p.yaml", "/base");
    } catch (const fbsched::config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(parse("{plugin: x.so, name: y}").find("scheduler.policy.name"), std::string::npos)
      << parse("{plugin: x.so, name: y}");
  EXPECT_NE(parse("{}").find("expected {plugin: FILE}"), std::string::npos) << parse("{}");
  EXPECT_EQ(parse("{plugin: lib/x.so}"), "");
}
