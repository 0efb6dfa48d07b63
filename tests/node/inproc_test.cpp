// SPDX-License-Identifier: Apache-2.0
// The in-process transport backend ("inproc"): the DDS semantics fbsched
// relies on, with no DDS.
#include <gtest/gtest.h>

#include <vector>

#include "support.hpp"

namespace {

using namespace fbsched;
using transport::Durability;
using transport::EventKind;
using transport::History;
using transport::QosProfile;
using transport::StatusEvent;

QosProfile qos(History h, std::int32_t depth, Durability d = Durability::volatile_) {
  QosProfile q;
  q.history = h;
  q.depth = depth;
  q.durability = d;
  return q;
}

msg::PeriodCommand command(std::uint32_t executor, std::uint64_t seq) {
  msg::PeriodCommand c;
  c.executor_id = executor;
  c.seq = seq;
  c.periods = {0.004};
  return c;
}

template <class T>
std::vector<T> take_all(transport::Reader<T>& r) {
  std::vector<transport::Sample<T>> buf;
  r.take(buf);
  std::vector<T> out;
  for (auto& s : buf)
    if (s.info.valid_data) out.push_back(std::move(s.data));
  return out;
}

std::vector<std::pair<std::uint32_t, std::uint64_t>> keys_and_seqs(
    const std::vector<msg::PeriodCommand>& v) {
  std::vector<std::pair<std::uint32_t, std::uint64_t>> out;
  for (const auto& c : v) out.emplace_back(c.executor_id, c.seq);
  return out;
}

constexpr auto kTopic = "test/commands";

TEST(Inproc, KeepLastKeepsTheNewestDepthSamplesOfEachInstance) {
  auto p = test::inproc(150);
  auto r = p.create_reader<msg::PeriodCommand>(kTopic, qos(History::keep_last, 2));
  auto w = p.create_writer<msg::PeriodCommand>(kTopic, qos(History::keep_last, 2));

  for (std::uint64_t s = 1; s <= 3; ++s) ASSERT_TRUE(w.write(command(1, s)));
  for (std::uint64_t s = 1; s <= 3; ++s) ASSERT_TRUE(w.write(command(2, 10 + s)));
  ASSERT_TRUE(w.write(command(3, 100)));

  const std::vector<std::pair<std::uint32_t, std::uint64_t>> want{
      {1, 2}, {1, 3}, {2, 12}, {2, 13}, {3, 100}};
  EXPECT_EQ(keys_and_seqs(take_all(r)), want);
  EXPECT_TRUE(take_all(r).empty());
}

TEST(Inproc, KeepAllKeepsEverySampleInOrder) {
  auto p = test::inproc(151);
  auto r = p.create_reader<msg::PeriodCommand>(kTopic, qos(History::keep_all, 1));
  auto w = p.create_writer<msg::PeriodCommand>(kTopic, qos(History::keep_last, 1));

  for (std::uint64_t s = 1; s <= 50; ++s) ASSERT_TRUE(w.write(command(1, s)));

  const auto got = take_all(r);
  ASSERT_EQ(got.size(), 50u);
  for (std::uint64_t s = 1; s <= 50; ++s) EXPECT_EQ(got[s - 1].seq, s);
}

TEST(Inproc, TransientLocalReplaysTheNewestDepthSamplesPerInstanceToALateReader) {
  auto p = test::inproc(152);
  auto w = p.create_writer<msg::PeriodCommand>(
      kTopic, qos(History::keep_last, 2, Durability::transient_local));
  for (std::uint64_t s = 1; s <= 4; ++s) ASSERT_TRUE(w.write(command(1, s)));
  ASSERT_TRUE(w.write(command(2, 7)));

  int data_callbacks = 0;
  auto late = p.create_reader<msg::PeriodCommand>(
      kTopic, qos(History::keep_all, 1, Durability::transient_local),
      {.on_data_available = [&] { ++data_callbacks; }});
  auto late_volatile = p.create_reader<msg::PeriodCommand>(kTopic, qos(History::keep_all, 1));

  const std::vector<std::pair<std::uint32_t, std::uint64_t>> want{{1, 3}, {1, 4}, {2, 7}};
  EXPECT_EQ(keys_and_seqs(take_all(late)), want);
  EXPECT_EQ(data_callbacks, 1);
  EXPECT_TRUE(take_all(late_volatile).empty()) << "a volatile reader gets no history";
}

TEST(Inproc, MatchedCountsAndEventsFollowEndpointsAsTheyComeAndGo) {
  auto p = test::inproc(153);
  std::vector<StatusEvent> wev, rev;
  auto w = p.create_writer<msg::PeriodCommand>(
      kTopic, qos(History::keep_last, 1),
      {.on_event = [&](const StatusEvent& e) { wev.push_back(e); }});
  EXPECT_EQ(w.matched_count(), 0);

  auto r1 = std::make_optional(p.create_reader<msg::PeriodCommand>(
      kTopic, qos(History::keep_last, 1),
      {.on_event = [&](const StatusEvent& e) { rev.push_back(e); }}));
  {
    auto r2 = p.create_reader<msg::PeriodCommand>(kTopic, qos(History::keep_last, 1));
    EXPECT_EQ(w.matched_count(), 2);
    EXPECT_EQ(r1->matched_count(), 1);
  }
  EXPECT_EQ(w.matched_count(), 1) << "the second reader went";

  ASSERT_EQ(wev.size(), 3u);
  EXPECT_EQ(wev[0].kind, EventKind::matched);
  EXPECT_EQ(wev[0].current_count, 1);
  EXPECT_EQ(wev[1].kind, EventKind::matched);
  EXPECT_EQ(wev[1].current_count, 2);
  EXPECT_EQ(wev[2].kind, EventKind::unmatched);
  EXPECT_EQ(wev[2].current_count, 1);

  // The reader matched the writer on creation (and saw it alive).
  ASSERT_GE(rev.size(), 1u);
  EXPECT_EQ(rev[0].kind, EventKind::matched);
  EXPECT_EQ(rev[0].current_count, 1);
  rev.clear();
  {
    auto w2 = p.create_writer<msg::PeriodCommand>(kTopic, qos(History::keep_last, 1));
    EXPECT_EQ(r1->matched_count(), 2);
  }
  EXPECT_EQ(r1->matched_count(), 1);
  std::vector<std::pair<EventKind, std::int32_t>> matches;
  for (const auto& e : rev)
    if (e.kind == EventKind::matched || e.kind == EventKind::unmatched)
      matches.emplace_back(e.kind, e.current_count);
  const std::vector<std::pair<EventKind, std::int32_t>> want{{EventKind::matched, 2},
                                                             {EventKind::unmatched, 1}};
  EXPECT_EQ(matches, want);

  r1.reset();
  EXPECT_EQ(w.matched_count(), 0);
  EXPECT_EQ(wev.back().kind, EventKind::unmatched);
  EXPECT_EQ(wev.back().current_count, 0);
}

TEST(Inproc, ALostWriterIsUnmatchedAndNotAliveOnTheReader) {
  auto p = test::inproc(154);
  std::vector<StatusEvent> rev;
  auto r = p.create_reader<msg::PeriodCommand>(
      kTopic, qos(History::keep_last, 1),
      {.on_event = [&](const StatusEvent& e) { rev.push_back(e); }});
  {
    auto w = p.create_writer<msg::PeriodCommand>(kTopic, qos(History::keep_last, 1));
    EXPECT_EQ(r.matched_count(), 1);
    rev.clear();
  }
  EXPECT_EQ(r.matched_count(), 0);
  ASSERT_EQ(rev.size(), 2u);
  EXPECT_EQ(rev[0].kind, EventKind::unmatched);
  EXPECT_EQ(rev[0].current_count, 0);
  EXPECT_EQ(rev[1].kind, EventKind::liveliness_changed);
  EXPECT_EQ(rev[1].alive_count, 0);
}

TEST(Inproc, DataAvailableIsCalledOncePerWriteAfterTheSampleIsTakeable) {
  auto p = test::inproc(155);
  std::optional<transport::Reader<msg::PeriodCommand>> r;
  std::vector<std::uint64_t> taken_in_callback;
  r.emplace(p.create_reader<msg::PeriodCommand>(kTopic, qos(History::keep_all, 1),
                                                {.on_data_available = [&] {
                                                  // A handler may take: the lock is released.
                                                  for (const auto& c : take_all(*r))
                                                    taken_in_callback.push_back(c.seq);
                                                }}));
  auto w = p.create_writer<msg::PeriodCommand>(kTopic, qos(History::keep_last, 1));

  for (std::uint64_t s = 1; s <= 3; ++s) ASSERT_TRUE(w.write(command(1, s)));

  EXPECT_EQ(taken_in_callback, (std::vector<std::uint64_t>{1, 2, 3}));
}

TEST(Inproc, AReaderOnAnotherDomainIdSeesNothing) {
  auto a = test::inproc(156);
  auto b = test::inproc(157);
  int callbacks = 0;
  auto far = b.create_reader<msg::PeriodCommand>(kTopic, qos(History::keep_all, 1),
                                                 {.on_data_available = [&] { ++callbacks; }});
  auto near = a.create_reader<msg::PeriodCommand>(kTopic, qos(History::keep_all, 1));
  auto w = a.create_writer<msg::PeriodCommand>(
      kTopic, qos(History::keep_last, 1, Durability::transient_local));

  ASSERT_TRUE(w.write(command(1, 1)));

  EXPECT_EQ(take_all(near).size(), 1u);
  EXPECT_EQ(w.matched_count(), 1);
  EXPECT_EQ(far.matched_count(), 0);
  EXPECT_TRUE(take_all(far).empty());
  EXPECT_EQ(callbacks, 0);
}

TEST(Inproc, AnotherParticipantOnTheSameDomainIdSeesTheSamples) {
  auto a = test::inproc(158);
  auto b = test::inproc(158);
  auto r = b.create_reader<msg::PeriodCommand>(kTopic, qos(History::keep_all, 1));
  auto w = a.create_writer<msg::PeriodCommand>(kTopic, qos(History::keep_last, 1));

  ASSERT_TRUE(w.write(command(4, 9)));

  const auto got = take_all(r);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].executor_id, 4u);
  EXPECT_EQ(got[0].seq, 9u);
  EXPECT_EQ(got[0].periods, std::vector<double>{0.004});
}

}  // namespace
