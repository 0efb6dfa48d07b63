// SPDX-License-Identifier: Apache-2.0
// QoS profiles are read through the checked reader: duplicate keys are rejected
// with origin:line: key, in the transport's own error type. No DDS.
#include <gtest/gtest.h>

#include <filesystem>

#include "fbsched/transport/error.hpp"
#include "fbsched/transport/qos.hpp"

namespace fbsched::transport {
namespace {

std::string what_of(const std::string& yaml) {
  try {
    (void)QosLibrary::parse(yaml, "my-qos.yaml");
  } catch (const TransportError& e) {
    return e.what();
  }
  return "no error";
}

TEST(QosYaml, DuplicateKeyIsRejectedWithFileLineAndKey) {
  EXPECT_EQ(what_of("profiles:\n  a:\n    reliability: reliable\n    reliability: best_effort\n"),
            "my-qos.yaml:4: profiles.a.reliability: duplicate key (first at line 3)");
}

TEST(QosYaml, DuplicateProfileAndTopicAreRejected) {
  EXPECT_EQ(what_of("profiles:\n  a: {}\n  a: {}\n"),
            "my-qos.yaml:3: profiles.a: duplicate key (first at line 2)");
  EXPECT_EQ(what_of("profiles:\n  a: {}\ntopics:\n  t: a\n  t: a\n"),
            "my-qos.yaml:5: topics.t: duplicate key (first at line 4)");
}

TEST(QosYaml, ShippedProfilesLoad) {
  EXPECT_NO_THROW((void)QosLibrary::builtin());
  const auto lib =
      QosLibrary::load_file(std::string(FBSCHED_SOURCE_DIR) + "/deploy/qos/fbsched-qos.yaml");
  EXPECT_EQ(lib->profile_names(), QosLibrary::builtin()->profile_names());
}

TEST(QosYaml, UnreadableFileIsNamed) {
  try {
    (void)QosLibrary::load_file("/nonexistent/q.yaml");
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent/q.yaml: cannot open QoS file (no such file or unreadable)");
  }
}

}  // namespace
}  // namespace fbsched::transport
