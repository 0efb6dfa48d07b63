// SPDX-License-Identifier: Apache-2.0
// The transport contract, run once per (writer vendor, reader vendor) pair:
// the writer is fbsched_transport_peer in its own process, the reader lives
// in this test process. CMake sets FBSCHED_TEST_WRITER, FBSCHED_TEST_READER
// and FBSCHED_TEST_DOMAIN (a domain id of its own for each ctest test).

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <fbsched/transport/transport.hpp>
#include <map>
#include <mutex>
#include <thread>

#include "child_process.hpp"

namespace tr = fbsched::transport;
namespace msg = fbsched::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : fallback;
}

// Events as the reader saw them, with arrival times.
class EventLog {
 public:
  tr::EventHandler handler() {
    return [this](const tr::StatusEvent& e) {
      std::lock_guard lock(mutex_);
      events_.push_back({Clock::now(), e});
      changed_.notify_all();
    };
  }
  /// First event after `after` that satisfies `pred`, waiting up to `timeout`.
  template <class Pred>
  std::optional<Clock::time_point> wait_for(Clock::time_point after,
                                            std::chrono::milliseconds timeout, Pred pred) {
    std::unique_lock lock(mutex_);
    std::optional<Clock::time_point> found;
    changed_.wait_for(lock, timeout, [&] {
      for (const auto& [t, e] : events_) {
        if (t >= after && pred(e)) {
          found = t;
          return true;
        }
      }
      return false;
    });
    return found;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::pair<Clock::time_point, tr::StatusEvent>> events_;
};

// Handshake probes carry executor_id 0; the cases use ids from 1.
template <class T>
void drop_probes(std::vector<tr::Sample<T>>& v) {
  if constexpr (requires(T t) { t.executor_id; }) {
    std::erase_if(v, [](const auto& s) { return s.info.valid_data && s.data.executor_id == 0; });
  }
}

template <class T>
std::vector<tr::Sample<T>> take_until(tr::Reader<T>& reader, std::size_t n,
                                      std::chrono::milliseconds timeout) {
  std::vector<tr::Sample<T>> out;
  const auto end = Clock::now() + timeout;
  while (out.size() < n && Clock::now() < end) {
    if (reader.wait_for_data(20ms)) reader.take(out);
    drop_probes(out);
  }
  return out;
}

class Contract : public ::testing::Test {
 protected:
  void SetUp() override {
    writer_ = env_or("FBSCHED_TEST_WRITER", std::string(tr::default_vendor()).c_str());
    reader_vendor_ = env_or("FBSCHED_TEST_READER", std::string(tr::default_vendor()).c_str());
    domain_ = static_cast<std::uint32_t>(std::stoul(env_or("FBSCHED_TEST_DOMAIN", "60")));
    tr::ParticipantOptions o;
    o.vendor = reader_vendor_;
    o.domain_id = domain_;
    o.name = "fbsched-contract-reader";
    participant_ = std::make_unique<tr::Participant>(o);
  }

  // A topic name no earlier case (or a lingering killed peer) uses.
  std::string topic(const std::string& name) const {
    return "fbsched/test/" + name + "/" + std::to_string(getpid());
  }

  std::unique_ptr<fbsched::test::ChildProcess> spawn(const std::string& role,
                                                     const std::string& topic_name,
                                                     std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {
        FBSCHED_TEST_PEER, "--dds-vendor", writer_,   "--dds-domain", std::to_string(domain_),
        "--role",          role,           "--topic", topic_name};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<fbsched::test::ChildProcess>(argv);
  }

  // The peer probes (executor_id 0) until a probe has arrived here: then the
  // data path is known to work and the real samples may go.
  template <class R>
  void handshake(R& reader, fbsched::test::ChildProcess& peer) {
    ASSERT_TRUE(peer.wait_for_line("MATCHED", 15s)) << peer.transcript();
    decltype(take_until(reader, 1, 0ms)) probes;
    const auto end = Clock::now() + 10s;
    while (probes.empty() && Clock::now() < end) {
      if (reader.wait_for_data(20ms)) reader.take(probes);
    }
    ASSERT_FALSE(probes.empty()) << "no probe arrived from the peer";
    peer.write_line("GO");
  }

  std::string writer_, reader_vendor_;
  std::uint32_t domain_ = 0;
  std::unique_ptr<tr::Participant> participant_;
};

TEST_F(Contract, KeyedInstancesAreKeptApart) {
  tr::QosProfile q;
  q.history = tr::History::keep_all;
  auto reader = participant_->create_reader<msg::ActuatorCommand>(topic("keyed"), q);
  auto peer = spawn("keyed", reader.topic(), {"--keys", "20", "--count", "3"});
  ASSERT_NO_FATAL_FAILURE(handshake(reader, *peer));
  ASSERT_TRUE(peer->wait_for_line("WRITTEN", 15s)) << peer->transcript();

  auto got = take_until(reader, 60, 5s);
  std::string seen;
  for (const auto& s : got) {
    seen += std::to_string(s.data.executor_id) + "/" + std::to_string(s.data.loop_id) + "#" +
            std::to_string(s.data.seq) + " ";
  }
  ASSERT_EQ(got.size(), 60u) << seen;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint64_t>> seqs;
  for (const auto& s : got) {
    ASSERT_TRUE(s.info.valid_data);
    ASSERT_EQ(s.data.u.size(), 2u);
    // The payload was derived from the key: a mixed-up instance would show here.
    EXPECT_EQ(s.data.u[0], s.data.executor_id * 100.0 + s.data.loop_id);
    EXPECT_EQ(s.data.u[1], static_cast<double>(s.data.seq));
    seqs[{s.data.executor_id, s.data.loop_id}].push_back(s.data.seq);
  }
  EXPECT_EQ(seqs.size(), 20u);
  for (const auto& [key, v] : seqs) EXPECT_EQ(v, (std::vector<std::uint64_t>{1, 2, 3}));
}

TEST_F(Contract, LateJoiningReaderGetsLastSamplePerKeyWithin500ms) {
  const std::string name = topic("late");
  auto peer = spawn("late", name, {"--keys", "20", "--count", "3"});
  ASSERT_TRUE(peer->wait_for_line("WRITTEN", 15s)) << peer->transcript();
  std::this_thread::sleep_for(300ms);  // the reader is late: the samples are history now

  const auto start = Clock::now();
  auto reader =
      participant_->create_reader<msg::PeriodCommand>(name, participant_->qos().profile("command"));
  auto got = take_until(reader, 20, 2s);
  const auto elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);

  ASSERT_EQ(got.size(), 20u) << "after " << elapsed.count() << " ms";
  EXPECT_LE(elapsed.count(), 500) << "late joiner waited too long";
  std::map<std::uint32_t, int> per_key;
  for (const auto& s : got) {
    ++per_key[s.data.executor_id];
    EXPECT_EQ(s.data.seq, 3u) << "executor " << s.data.executor_id << " got a stale command";
    EXPECT_EQ(s.data.policy, "test-" + std::to_string(s.data.executor_id));
  }
  EXPECT_EQ(per_key.size(), 20u);
  std::vector<tr::Sample<msg::PeriodCommand>> more;
  std::this_thread::sleep_for(200ms);
  reader.take(more);
  EXPECT_TRUE(more.empty()) << "keep-last 1 replayed more than the last sample";
  RecordProperty("late_join_ms", static_cast<int>(elapsed.count()));
  std::cout << "late joiner had all 20 keys after " << elapsed.count() << " ms\n";
}

TEST_F(Contract, TenThousandReliableSamplesArriveInOrderWithoutLossOrDuplicates) {
  auto reader = participant_->create_reader<msg::UtilisationReport>(
      topic("stream"), participant_->qos().profile("lockstep"));
  constexpr int kCount = 10000, kKeys = 4;
  auto peer = spawn("stream", reader.topic(),
                    {"--count", std::to_string(kCount), "--keys", std::to_string(kKeys)});
  ASSERT_NO_FATAL_FAILURE(handshake(reader, *peer));
  auto got = take_until(reader, kCount, 60s);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kCount)) << peer->transcript();
  std::this_thread::sleep_for(300ms);
  reader.take(got);
  drop_probes(got);
  EXPECT_EQ(got.size(), static_cast<std::size_t>(kCount)) << "extra (duplicate) samples arrived";

  std::map<std::uint32_t, std::uint64_t> last;
  for (const auto& s : got) {
    auto& prev = last[s.data.executor_id];
    ASSERT_EQ(s.data.seq, prev + 1)
        << "executor " << s.data.executor_id << ": gap, duplicate or reorder";
    prev = s.data.seq;
  }
  ASSERT_EQ(last.size(), static_cast<std::size_t>(kKeys));
  for (const auto& [key, seq] : last) EXPECT_EQ(seq, static_cast<std::uint64_t>(kCount / kKeys));
}

TEST_F(Contract, ValuesOverAnIdlBoundAreRejectedWithAnError) {
  tr::QosProfile q;
  q.history = tr::History::keep_all;
  auto reader = participant_->create_reader<msg::PeriodCommand>(topic("bounds"), q);
  auto peer = spawn("bounds", reader.topic());
  ASSERT_NO_FATAL_FAILURE(handshake(reader, *peer));
  auto seq = peer->wait_for_line("SEQUENCE", 15s);
  ASSERT_TRUE(seq) << peer->transcript();
  EXPECT_NE(seq->find("rejected PeriodCommand.periods has 17 elements, IDL bound is 16"),
            std::string::npos)
      << *seq;
  auto str = peer->wait_for_line("STRING", 5s);
  ASSERT_TRUE(str) << peer->transcript();
  EXPECT_NE(str->find("rejected PeriodCommand.policy is 33 bytes, IDL bound is 32"),
            std::string::npos)
      << *str;
  auto at = peer->wait_for_line("AT_BOUND", 5s);
  ASSERT_TRUE(at);
  EXPECT_EQ(*at, "AT_BOUND accepted");

  auto got = take_until(reader, 1, 5s);
  std::this_thread::sleep_for(200ms);
  reader.take(got);
  drop_probes(got);
  ASSERT_EQ(got.size(), 1u) << "a rejected sample went out";
  EXPECT_EQ(got[0].data.seq, 3u);
  EXPECT_EQ(got[0].data.periods.size(), msg::kMaxTasks);
  EXPECT_EQ(got[0].data.policy, std::string(msg::kMaxName, 'x'));
}

TEST_F(Contract, DeadlineAndLivelinessLossAreReportedWithinTwicePeriodAfterKill9) {
  constexpr auto kDeadline = 200ms;
  constexpr auto kLease = 500ms;
  tr::QosProfile q;
  q.reliability = tr::Reliability::best_effort;
  q.deadline = kDeadline;
  q.liveliness_lease = kLease;
  EventLog log;
  auto reader =
      participant_->create_reader<msg::Heartbeat>(topic("kill"), q, {.on_event = log.handler()});
  auto peer = spawn("heartbeat", reader.topic());
  ASSERT_TRUE(peer->wait_for_line("BEATING", 15s)) << peer->transcript();
  ASSERT_TRUE(log.wait_for(Clock::time_point{}, 5s, [](const tr::StatusEvent& e) {
    return e.kind == tr::EventKind::liveliness_changed && e.alive_count >= 1;
  })) << "the writer never became alive";
  ASSERT_FALSE(take_until(reader, 3, 3s).empty());

  const auto killed = Clock::now();
  peer->kill9();
  auto deadline = log.wait_for(killed, 2 * kDeadline + 1s, [](const tr::StatusEvent& e) {
    return e.kind == tr::EventKind::deadline_missed;
  });
  auto dead = log.wait_for(killed, 2 * kLease + 1s, [](const tr::StatusEvent& e) {
    return e.kind == tr::EventKind::liveliness_changed && e.alive_count == 0 &&
           e.not_alive_count >= 1;
  });
  ASSERT_TRUE(deadline) << "no deadline_missed after kill -9";
  ASSERT_TRUE(dead) << "no liveliness_changed (not alive) after kill -9";
  const auto deadline_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(*deadline - killed).count();
  const auto dead_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(*dead - killed).count();
  EXPECT_LE(deadline_ms, 2 * kDeadline.count());
  EXPECT_LE(dead_ms, 2 * kLease.count());
  RecordProperty("deadline_missed_ms", static_cast<int>(deadline_ms));
  RecordProperty("liveliness_lost_ms", static_cast<int>(dead_ms));
  std::cout << "deadline_missed after " << deadline_ms << " ms, not alive after " << dead_ms
            << " ms\n";
}

struct IncompatibleCase {
  const char* offered;    // peer's profile
  const char* requested;  // our profile
  tr::QosPolicy policy;
};

class IncompatibleQos : public Contract, public ::testing::WithParamInterface<IncompatibleCase> {};

TEST_P(IncompatibleQos, IsReportedOnBothSidesWithThePolicyNamed) {
  const auto& c = GetParam();
  EventLog log;
  auto reader = participant_->create_reader<msg::Heartbeat>(
      topic(std::string("qos_") + c.requested), participant_->qos().profile(c.requested),
      {.on_event = log.handler()});
  auto peer = spawn("offer", reader.topic(), {"--qos-profile", c.offered});
  ASSERT_TRUE(peer->wait_for_line("OFFERING", 15s)) << peer->transcript();
  auto seen = log.wait_for(Clock::time_point{}, 10s, [&](const tr::StatusEvent& e) {
    return e.kind == tr::EventKind::incompatible_qos;
  });
  ASSERT_TRUE(seen) << "reader reported no incompatible QoS";
  std::optional<tr::QosPolicy> policy;
  log.wait_for(Clock::time_point{}, 0ms, [&](const tr::StatusEvent& e) {
    if (e.kind == tr::EventKind::incompatible_qos) policy = e.policy;
    return e.kind == tr::EventKind::incompatible_qos;
  });
  EXPECT_EQ(policy, c.policy) << "reader named "
                              << tr::to_string(policy.value_or(tr::QosPolicy::none));
  const std::string expected = "EVENT incompatible_qos " + std::string(tr::to_string(c.policy));
  EXPECT_TRUE(peer->wait_for_line(expected, 10s)) << "writer side: " << peer->transcript();
  EXPECT_EQ(reader.matched_count(), 0);
}

INSTANTIATE_TEST_SUITE_P(
    Policies, IncompatibleQos,
    ::testing::Values(IncompatibleCase{"heartbeat", "lockstep", tr::QosPolicy::reliability},
                      IncompatibleCase{"lockstep", "status", tr::QosPolicy::durability}),
    [](const auto& p) { return std::string(tr::to_string(p.param.policy)); });

}  // namespace
