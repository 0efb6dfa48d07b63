// SPDX-License-Identifier: Apache-2.0
// The job log on the wire: batches small enough never to be RTPS-fragmented
// (wire::kJobEventsPerBatch), numbered from 0, rebuilt entry for entry.
#include <gtest/gtest.h>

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

TEST(JobBatches, TheIdlBoundIsTheLargestBatch) {
  EXPECT_EQ(wire::job_batches(1, events(512), msg::kMaxJobEvents).size(), 2u);
  EXPECT_TRUE(wire::job_batches(1, {}).empty());
  EXPECT_THROW((void)wire::job_batches(1, events(3), 0), std::invalid_argument);
  EXPECT_THROW((void)wire::job_batches(1, events(3), msg::kMaxJobEvents + 1),
               std::invalid_argument);
}

}  // namespace
