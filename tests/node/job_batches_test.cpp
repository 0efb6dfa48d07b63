// SPDX-License-Identifier: Apache-2.0
// The job log on the wire: batches small enough never to be RTPS-fragmented
// (wire::kJobEventsPerBatch), numbered from 0, rebuilt entry for entry.
#include <gtest/gtest.h>

#include <span>
#include <stdexcept>
#include <vector>

#include "fbsched/wire/wire.hpp"

namespace {

using namespace fbsched;

std::vector<kernel::JobEvent> events(std::size_t n) {
  std::vector<kernel::JobEvent> v;
  for (std::size_t i = 0; i < n; ++i)
    v.push_back({static_cast<kernel::Time>(1000 * i), static_cast<std::uint32_t>(i % 3), i / 3,
                 static_cast<kernel::EventKind>(i % 7)});
  return v;
}

TEST(JobBatches, SplitInto32EntryBatchesNumberedFromZero) {
  const auto jobs = events(70);
  const auto b = wire::job_batches(4, jobs);

  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].events.size(), 32u);
  EXPECT_EQ(b[1].events.size(), 32u);
  EXPECT_EQ(b[2].events.size(), 6u);
  std::vector<kernel::JobEvent> back;
  for (std::size_t k = 0; k < b.size(); ++k) {
    EXPECT_EQ(b[k].executor_id, 4u);
    EXPECT_EQ(b[k].seq, k);
    const auto s = wire::from_msg(b[k]);
    EXPECT_EQ(s.seq, k);
    back.insert(back.end(), s.events.begin(), s.events.end());
  }
  EXPECT_EQ(back, jobs);
}

// The executor sends full batches at each window and the rest at the end: the
// same batches, numbered the same, as the whole log at once.
TEST(JobBatches, ALogSentInPartsGivesTheBatchesOfTheWholeLog) {
  const auto jobs = events(100);
  const std::span<const kernel::JobEvent> all(jobs);
  auto parts = wire::job_batches(2, all.first(64), wire::kJobEventsPerBatch, 0);
  for (auto& b : wire::job_batches(2, all.subspan(64), wire::kJobEventsPerBatch, 2))
    parts.push_back(std::move(b));
  const auto whole = wire::job_batches(2, jobs);

  ASSERT_EQ(parts.size(), whole.size());
  ASSERT_EQ(whole.size(), 4u);
  for (std::size_t k = 0; k < whole.size(); ++k) {
    EXPECT_EQ(parts[k].seq, whole[k].seq);
    EXPECT_EQ(wire::from_msg(parts[k]).events, wire::from_msg(whole[k]).events) << k;
  }
}

TEST(JobBatches, TheIdlBoundIsTheLargestBatch) {
  EXPECT_EQ(wire::job_batches(1, events(512), msg::kMaxJobEvents).size(), 2u);
  EXPECT_TRUE(wire::job_batches(1, {}).empty());
  EXPECT_THROW((void)wire::job_batches(1, events(3), 0), std::invalid_argument);
  EXPECT_THROW((void)wire::job_batches(1, events(3), msg::kMaxJobEvents + 1),
               std::invalid_argument);
}

// Each trace writer's primer (wire::kPrimerSeq) is recognised, and no real sample is one.
TEST(TracePrimers, ThePrimersAreRecognisedAndNoRealSampleIsOne) {
  EXPECT_TRUE(wire::is_primer(wire::invocation_primer(3)));
  EXPECT_TRUE(wire::is_primer(wire::window_primer(3)));
  const auto jp = wire::job_events_primer(3);
  EXPECT_TRUE(wire::is_primer(jp));
  EXPECT_EQ(jp.executor_id, 3u);
  EXPECT_TRUE(jp.events.empty());
  const auto pp = wire::plant_trace_primer(3);
  EXPECT_TRUE(wire::is_primer(pp));
  EXPECT_TRUE(pp.outputs.empty());
  for (const auto& b : wire::job_batches(3, events(100))) EXPECT_FALSE(wire::is_primer(b));
  msg::PlantTrace first_block{};
  EXPECT_FALSE(wire::is_primer(first_block));  // grid index 0
  msg::InvocationRecord first_invocation{};
  EXPECT_FALSE(wire::is_primer(first_invocation));  // seq 0
}

}  // namespace
