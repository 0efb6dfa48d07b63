// SPDX-License-Identifier: Apache-2.0
// The one checked-YAML reader (fbsched/config/yaml.hpp) and the configuration
// files it serves: duplicate keys are rejected everywhere with file:line:key.
#include "fbsched/config/yaml.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fbsched/config/scenario.hpp"
#include "fbsched/sched/fuzzy_table.hpp"

namespace fbsched::config {
namespace {

// The ConfigError that `f` throws (fails the test if none).
template <class F>
ConfigError error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", 0, 0, "", "");
}

TEST(Yaml, DuplicateKeyIsRejectedAtTheSecondOneWithItsPath) {
  const ConfigError e =
      error_of([] { (void)parse_yaml("a:\n  b: [{c: 1, d: 2}, {c: 1, c: 3}]\n", "f.yaml"); });
  EXPECT_STREQ(e.what(), "f.yaml:2:28: a.b[1].c: duplicate key (first at line 2)");
  EXPECT_EQ(e.file(), "f.yaml");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.column(), 28);
  EXPECT_EQ(e.key(), "a.b[1].c");
  EXPECT_EQ(e.message(), "duplicate key (first at line 2)");
}

TEST(Yaml, DuplicateKeyInAFreeFormMappingIsRejectedToo) {
  const ConfigError e =
      error_of([] { (void)parse_yaml("env:\n  A: x\n  B: y\n  A: z\n", "f.yaml"); });
  EXPECT_STREQ(e.what(), "f.yaml:4:3: env.A: duplicate key (first at line 2)");
}

TEST(Yaml, MalformedYamlNamesFileLineAndColumn) {
  const ConfigError e = error_of([] { (void)parse_yaml("a: [1, 2\n", "f.yaml"); });
  EXPECT_EQ(e.file(), "f.yaml");
  EXPECT_GT(e.line(), 0);
  EXPECT_EQ(e.message().rfind("malformed YAML: ", 0), 0u) << e.what();
}

TEST(Yaml, GettersNameTheKeyPathAndPosition) {
  const Node root = parse_yaml("top:\n  n: 1.5\n  s: word\n  l: [1, 2, x]\n  i: 7\n", "f.yaml");
  const Node top = root["top"];
  EXPECT_DOUBLE_EQ(top["n"].number(), 1.5);
  EXPECT_EQ(top["s"].text(), "word");
  EXPECT_EQ(top["i"].integer(0, 10), 7);
  EXPECT_EQ(top["n"].key(), "top.n");
  EXPECT_EQ(top["n"].line(), 2);
  EXPECT_STREQ(error_of([&] { (void)top["s"].number(); }).what(),
               "f.yaml:3:6: top.s: expected a number, got 'word'");
  EXPECT_STREQ(error_of([&] { (void)top["l"].numbers(); }).what(),
               "f.yaml:4:13: top.l[2]: expected a number, got 'x'");
  EXPECT_STREQ(error_of([&] { (void)top["n"].integer(); }).what(),
               "f.yaml:2:6: top.n: expected an integer, got '1.5'");
  EXPECT_STREQ(error_of([&] { (void)top["i"].integer(0, 5); }).what(),
               "f.yaml:5:6: top.i: must be in 0..5, got 7");
}

TEST(Yaml, MissingKeyIsReportedAtItsParent) {
  const Node root = parse_yaml("a: 1\nb:\n  c: 2\n", "f.yaml");
  const Node missing = root["b"]["d"];
  EXPECT_FALSE(missing.defined());
  EXPECT_TRUE(missing.is_null());
  EXPECT_EQ(missing.key(), "b.d");
  EXPECT_STREQ(error_of([&] { (void)missing.require(); }).what(),
               "f.yaml:3:3: b.d: required key is missing");
  EXPECT_DOUBLE_EQ(missing.number_or(4.0), 4.0);
  EXPECT_EQ(missing.text_or("x"), "x");
}

TEST(Yaml, UnknownKeysAreRejectedAndTheAllowedOnesListed) {
  const Node root = parse_yaml("a: 1\nbee: 2\n", "f.yaml");
  EXPECT_STREQ(error_of([&] {
                 root.expect_map({"a", "b"});
               }).what(),
               "f.yaml:2:1: bee: unknown key (allowed: a, b)");
  EXPECT_NO_THROW(root.expect_map({"a", "bee"}));
}

TEST(Yaml, FiniteAndRangeChecks) {
  const Node root = parse_yaml("x: .nan\ny: -2\nz: maybe\n", "f.yaml");
  EXPECT_STREQ(error_of([&] { (void)root["x"].number(); }).what(),
               "f.yaml:1:4: x: must be finite, got '.nan'");
  EXPECT_STREQ(error_of([&] {
                 (void)root["y"].number([](double v) { return v > 0; }, "must be > 0");
               }).what(),
               "f.yaml:2:4: y: must be > 0, got -2");
  EXPECT_STREQ(error_of([&] { (void)root["z"].boolean(); }).what(),
               "f.yaml:3:4: z: expected true or false");
  enum class C { a, b };
  EXPECT_EQ(parse_yaml("k: b\n", "f.yaml")["k"].choice<C>({{"a", C::a}, {"b", C::b}}), C::b);
  EXPECT_STREQ(error_of([&] {
                 (void)root["z"].choice<C>({{"a", C::a}, {"b", C::b}});
               }).what(),
               "f.yaml:3:4: z: 'maybe' is not one of: a, b");
}

TEST(Yaml, UnreadableFileIsNamed) {
  const ConfigError e = error_of([] { (void)load_yaml("/nonexistent/x.yaml", "QoS file"); });
  EXPECT_STREQ(e.what(), "/nonexistent/x.yaml: cannot open QoS file (no such file or unreadable)");
}

// Issue 9: a scenario with a key given twice is rejected at the second one.
TEST(Yaml, ScenarioWithADuplicateKeyIsRejected) {
  const std::string yaml = R"(name: t
duration: 1.0
loops:
  - name: x
    transfer_function: {num: [1000], den: [0.5, 1, 0]}
target:
  waypoints: [{t: 0, p: [0]}, {t: 1, p: [1]}]
tasks:
  - name: c
    kind: control
    loop: x
    period: 0.003
    period: 0.004
    exec_time: {mean: [0.001]}
)";
  const ConfigError e = error_of([&] { (void)parse_scenario(yaml, "scenario.yaml"); });
  EXPECT_STREQ(e.what(), "scenario.yaml:13:5: tasks[0].period: duplicate key (first at line 12)");
  EXPECT_EQ(e.line(), 13);
  EXPECT_EQ(e.key(), "tasks[0].period");
}

TEST(Yaml, ShippedScenariosLoad) {
  for (const char* f : {"paper.yaml", "fleet-light.yaml", "fleet-heavy.yaml"})
    EXPECT_NO_THROW(
        (void)load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) / "deploy" / "scenarios" / f))
        << f;
}

// Table 2 is compiled into the library; it must equal the shipped data file.
TEST(Table2, CompiledInTableEqualsTheShippedFile) {
  const auto file = std::filesystem::path(FBSCHED_SOURCE_DIR) / "data/fuzzy/paper-table2.txt";
  EXPECT_EQ(sched::LookupTable::paper(), sched::LookupTable::load(file));
  EXPECT_EQ(sched::LookupTable::paper().at(-6, -6), 6);
  EXPECT_EQ(sched::LookupTable::paper().at(6, 6), -6);
}

}  // namespace
}  // namespace fbsched::config
