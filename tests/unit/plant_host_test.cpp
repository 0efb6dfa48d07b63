// SPDX-License-Identifier: Apache-2.0
// The plant host: in-order actuation whatever order the messages come in.
#include "fbsched/sim/plant_host.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <random>
#include <tuple>
#include <variant>
#include <vector>

using namespace fbsched::sim;

namespace {

fbsched::config::Scenario paper() {
  return fbsched::config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                                        "deploy/scenarios/paper.yaml");
}

constexpr Time kMs = 1'000'000;

using Message = std::variant<SampleRequest, Actuation>;

// What one executor sends on both loops, in the order it sends it: each
// request names the actuations sent before it.
std::vector<Message> lockstep(std::uint32_t executor) {
  std::vector<Message> m;
  for (std::uint32_t loop = 0; loop < 2; ++loop) {
    m.emplace_back(SampleRequest{executor, loop, 1, 1 * kMs, 0, std::nullopt});
    m.emplace_back(Actuation{executor, loop, 1, 1 * kMs, 1.0 + loop});
    m.emplace_back(SampleRequest{executor, loop, 2, 3 * kMs, 1, std::nullopt});
    m.emplace_back(Actuation{executor, loop, 2, 3 * kMs, -0.5});
    m.emplace_back(SampleRequest{executor, loop, 3, 7 * kMs, 2, std::nullopt});
    m.emplace_back(Actuation{executor, loop, 3, 7 * kMs, 0.25});
    m.emplace_back(SampleRequest{executor, loop, 4, 8 * kMs, 3, std::nullopt});
  }
  return m;
}

void feed(PlantHost& host, const Message& m) {
  if (const auto* r = std::get_if<SampleRequest>(&m))
    host.on_request(*r);
  else
    host.on_actuation(std::get<Actuation>(m));
}

// Answers in the order the host gives them, then sorted per loop and seq for comparison.
std::vector<SampleAnswer> run(PlantHost& host, const std::vector<Message>& messages) {
  std::vector<SampleAnswer> out;
  for (const auto& m : messages) {
    feed(host, m);
    host.answer(out);
  }
  std::stable_sort(out.begin(), out.end(), [](const SampleAnswer& a, const SampleAnswer& b) {
    return std::tie(a.executor_id, a.loop, a.request_seq) <
           std::tie(b.executor_id, b.loop, b.request_seq);
  });
  return out;
}

bool same(const std::vector<SampleAnswer>& a, const std::vector<SampleAnswer>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].executor_id != b[i].executor_id || a[i].loop != b[i].loop ||
        a[i].request_seq != b[i].request_seq || a[i].t != b[i].t || a[i].y != b[i].y)
      return false;
  return true;
}

}  // namespace

TEST(PlantHost, InOrderMessagesGiveTheSameOutputsAsThePlantCalledDirectly) {
  const auto sc = paper();
  PlantHost host(sc);
  PlantSim direct(sc);
  std::vector<double> expected;
  for (std::size_t loop = 0; loop < 2; ++loop) {
    expected.push_back(direct.sample(loop, 1 * kMs));
    direct.actuate(loop, 1 * kMs, 1.0 + static_cast<double>(loop));
    expected.push_back(direct.sample(loop, 3 * kMs));
    direct.actuate(loop, 3 * kMs, -0.5);
    expected.push_back(direct.sample(loop, 7 * kMs));
    direct.actuate(loop, 7 * kMs, 0.25);
    expected.push_back(direct.sample(loop, 8 * kMs));
  }

  const auto out = run(host, lockstep(5));

  ASSERT_EQ(out.size(), 8u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].executor_id, 5u);
    EXPECT_EQ(out[i].loop, i / 4);
    EXPECT_EQ(out[i].request_seq, i % 4 + 1);
    EXPECT_EQ(out[i].y, expected[i]) << "answer " << i;
  }
  EXPECT_NE(expected[2], expected[6]);  // the loops saw different inputs
}

TEST(PlantHost, ShuffledAndDuplicatedMessagesGiveTheSameAnswersAsInOrder) {
  const auto sc = paper();
  PlantHost ordered(sc), shuffled(sc), reversed(sc);
  const auto in_order = lockstep(5);
  auto mixed = in_order;
  std::mt19937 rng(42);
  std::shuffle(mixed.begin(), mixed.end(), rng);
  mixed.insert(mixed.end(), in_order.begin(), in_order.begin() + 5);  // late duplicates
  auto backwards = in_order;
  std::reverse(backwards.begin(), backwards.end());

  const auto a = run(ordered, in_order);
  const auto b = run(shuffled, mixed);
  const auto c = run(reversed, backwards);

  ASSERT_EQ(a.size(), 8u);
  EXPECT_TRUE(same(a, b));
  EXPECT_TRUE(same(a, c));
}

TEST(PlantHost, ARequestWaitsForTheActuationItNames) {
  const auto sc = paper();
  PlantHost host(sc);
  std::vector<SampleAnswer> out;
  host.on_request({1, 0, 1, 1 * kMs, 0, std::nullopt});
  host.on_request({1, 0, 2, 3 * kMs, 1, std::nullopt});
  host.answer(out);
  const std::size_t before = out.size();

  host.on_actuation({1, 0, 1, 1 * kMs, 1.0});
  host.answer(out);

  EXPECT_EQ(before, 1u);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].request_seq, 2u);
  EXPECT_EQ(out[1].t, 3 * kMs);
}

TEST(PlantHost, ALaterRequestWaitsForAnEarlierOneOnTheSameLoop) {
  const auto sc = paper();
  PlantHost host(sc);
  std::vector<SampleAnswer> out;
  host.on_request({1, 0, 2, 3 * kMs, 0, std::nullopt});
  host.answer(out);
  const std::size_t before = out.size();

  host.on_request({1, 0, 1, 1 * kMs, 0, std::nullopt});
  host.answer(out);

  EXPECT_EQ(before, 0u);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].request_seq, 1u);
  EXPECT_EQ(out[1].request_seq, 2u);
}

TEST(PlantHost, EndAppliesEveryPendingActuationAndFinishesThePlant) {
  const auto sc = paper();
  PlantHost host(sc);
  PlantSim direct(sc);
  direct.actuate(0, 2 * kMs, 1.0);
  direct.actuate(0, 4 * kMs, -1.0);
  direct.finish(10 * kMs);
  host.add(9);
  host.on_actuation({9, 0, 2, 4 * kMs, -1.0});
  host.on_actuation({9, 0, 1, 2 * kMs, 1.0});
  const bool ended_before = host.ended(9);

  host.end(9, 10 * kMs, true);

  EXPECT_FALSE(ended_before);
  EXPECT_TRUE(host.ended(9));
  EXPECT_TRUE(host.all_ended());
  ASSERT_NE(host.plant(9), nullptr);
  EXPECT_EQ(host.plant(9)->recorded(0), direct.recorded(0));
  EXPECT_EQ(host.plant(9)->recorded(0).size(), 11u);
  EXPECT_EQ(host.plant(9)->recorded(1).size(), 11u);
}

TEST(PlantHost, AnAbortedRunAppliesActuationsButDoesNotAdvance) {
  const auto sc = paper();
  PlantHost host(sc);
  host.on_actuation({9, 0, 1, 2 * kMs, 1.0});

  host.end(9, 10 * kMs, false);

  EXPECT_TRUE(host.ended(9));
  EXPECT_EQ(host.plant(9)->recorded(0).size(), 3u);  // grid points 0, 1 and 2 ms
  EXPECT_EQ(host.plant(9)->recorded(1).size(), 0u);
}

TEST(PlantHost, AllEndedNeedsEveryKnownExecutorToHaveEnded) {
  const auto sc = paper();
  PlantHost host(sc);
  const bool none = host.all_ended();
  host.add(1);
  host.add(2);
  host.end(1, 0, true);

  const bool one = host.all_ended();
  host.end(2, 0, true);

  EXPECT_FALSE(none);
  EXPECT_FALSE(one);
  EXPECT_TRUE(host.all_ended());
  EXPECT_FALSE(host.ended(3));
  EXPECT_EQ(host.plant(3), nullptr);
}

TEST(PlantHost, GridBlocksHandOutFullBlocksOnlyUnlessAllIsAsked) {
  const auto sc = paper();
  PlantHost host(sc);
  std::vector<SampleAnswer> answers;
  host.on_request(
      {4, 0, 1, 2 * kMs + 500'000, 0, std::nullopt});  // records grid points 0, 1, 2 of loop 0
  host.answer(answers);
  std::vector<GridBlock> full, again, rest;

  host.grid_blocks(2, false, full);
  host.grid_blocks(2, false, again);
  host.grid_blocks(2, true, rest);

  ASSERT_EQ(full.size(), 1u);
  EXPECT_EQ(full[0].executor_id, 4u);
  EXPECT_EQ(full[0].loop, 0u);
  EXPECT_EQ(full[0].first, 0u);
  EXPECT_EQ(full[0].grid_period, 1 * kMs);
  EXPECT_EQ(full[0].values.size(), 2u);
  EXPECT_TRUE(again.empty());
  ASSERT_EQ(rest.size(), 1u);
  EXPECT_EQ(rest[0].first, 2u);
  EXPECT_EQ(rest[0].values, (std::vector<double>{host.plant(4)->recorded(0)[2]}));
}

TEST(PlantHost, SetPublishedRewindsAFailedHandOut) {
  const auto sc = paper();
  PlantHost host(sc);
  std::vector<SampleAnswer> answers;
  host.on_request({4, 1, 1, 2 * kMs + 500'000, 0, std::nullopt});
  host.answer(answers);
  const auto before = host.published(4);
  std::vector<GridBlock> lost, retried;
  host.grid_blocks(8, true, lost);

  host.set_published(4, before);
  host.grid_blocks(8, true, retried);

  EXPECT_EQ(before, (std::vector<std::size_t>{0, 0}));
  ASSERT_EQ(retried.size(), 1u);
  EXPECT_EQ(retried[0].loop, 1u);
  EXPECT_EQ(retried[0].values, lost[0].values);
  EXPECT_EQ(host.published(4), (std::vector<std::size_t>{0, 3}));
}

TEST(PlantHost, AnEndedExecutorsGridGoesOutWhole) {
  const auto sc = paper();
  PlantHost host(sc);
  host.end(2, 10 * kMs, true);  // grid points 0 ... 10 ms: 11 per loop
  std::vector<GridBlock> out;

  host.grid_blocks(4, false, out);

  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(out[2].first, 8u);
  EXPECT_EQ(out[2].values.size(), 3u);
  EXPECT_EQ(out[5].loop, 1u);
  EXPECT_EQ(out[5].values.size(), 3u);
}

TEST(PlantHost, ALoopOutsideTheScenarioIsRefused) {
  const auto sc = paper();
  PlantHost host(sc);

  EXPECT_THROW(host.on_request({1, 2, 1, 0, 0, std::nullopt}), std::invalid_argument);
  EXPECT_THROW(host.on_actuation({1, 2, 1, 0, 0.0}), std::invalid_argument);
}

// The piggyback (one exchange per control job): an actuation carried by the
// next request of its loop counts as if it had come on its own, first.
TEST(PlantHost, ActuationsCarriedByTheNextRequestGiveTheSameAnswersAsOnTheirOwn) {
  const auto sc = paper();
  const auto alone = lockstep(3);
  std::vector<Message> carried;
  std::optional<Actuation> held[2];
  for (const auto& m : alone)
    if (const auto* a = std::get_if<Actuation>(&m)) {
      held[a->loop] = *a;
    } else {
      auto r = std::get<SampleRequest>(m);
      r.carried = held[r.loop];
      held[r.loop].reset();
      carried.emplace_back(r);
    }
  ASSERT_EQ(carried.size(), 8u);  // the last request of each loop carries actuation 3
  auto both = carried;            // and each actuation also came on its own, late
  both.insert(both.end(), alone.begin(), alone.end());
  auto mixed = carried;
  std::mt19937 rng(7);
  std::shuffle(mixed.begin(), mixed.end(), rng);

  PlantHost a(sc), b(sc), c(sc), d(sc);
  const auto expected = run(a, alone);
  ASSERT_EQ(expected.size(), 8u);
  EXPECT_TRUE(same(run(b, carried), expected));
  EXPECT_TRUE(same(run(c, both), expected));
  EXPECT_TRUE(same(run(d, mixed), expected));
}

TEST(PlantHost, ARequestCarryingAnotherLoopsActuationIsRefused) {
  const auto sc = paper();
  PlantHost host(sc);
  SampleRequest r{1, 0, 1, 0, 0, Actuation{1, 1, 1, 0, 0.5}};
  EXPECT_THROW(host.on_request(r), std::invalid_argument);
  r.carried = Actuation{2, 0, 1, 0, 0.5};
  EXPECT_THROW(host.on_request(r), std::invalid_argument);
}
