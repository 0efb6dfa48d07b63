// SPDX-License-Identifier: Apache-2.0
// Baseline for tools/bench-transport.sh: the same report/command ping-pong as
// tests/bench/transport_pingpong.cpp, written directly against Fast DDS and
// the generated types (same QoS, same loopback profile, no fbsched layer).
// It lives here because only src/transport/fastdds/ may include Fast DDS.
//
//   fbsched_bench_raw_fastdds ping|pong DOMAIN [SAMPLES] [WARMUP] [wait|listener]
//
// wait (default): each side waits with wait_for_unread_message and takes on
// its own thread. listener: each side answers inside on_data_available, on
// Fast DDS's receive thread (the ping writes its next request there too), as
// ddsperf does by default for Cyclone: the vendor's raw listener round trip.

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "embedded.hpp"
#include "fbsched_msg.h"
#include "fbsched_msgPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
namespace w = fbsched_fastdds::msg;
using RC = eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

namespace {

template <class Q>
void qos(Q& q) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.data_sharing().off();
}

// Listener mode: the whole ping-pong runs on the receive threads.
class Pong final : public fdds::DataReaderListener {
 public:
  fdds::DataWriter* writer = nullptr;
  void on_data_available(fdds::DataReader* reader) override {
    while (reader->take_next_sample(&in_, &info_) == RC::RETCODE_OK) {
      if (!info_.valid_data) continue;
      out_.executor_id(in_.executor_id());
      out_.seq(in_.seq());
      out_.periods(in_.periods());
      out_.report_wall_ns(in_.wall_ns());
      writer->write(&out_);
    }
  }

 private:
  w::UtilisationReport in_;
  w::PeriodCommand out_;
  fdds::SampleInfo info_;
};

class Ping final : public fdds::DataReaderListener {
 public:
  Ping(int warmup, int samples) : warmup_(warmup), total_(warmup + samples) {
    r_.executor_id(1);
    r_.measured_utilisation(0.85);
    r_.periods({0.003, 0.004});
    rtt.reserve(static_cast<std::size_t>(samples));
  }
  fdds::DataWriter* writer = nullptr;
  std::vector<double> rtt;
  void send() {
    r_.seq(static_cast<std::uint64_t>(++sent_));
    t0_ = Clock::now();
    r_.wall_ns(t0_.time_since_epoch().count());
    writer->write(&r_);
  }
  void on_data_available(fdds::DataReader* reader) override {
    bool answered = false;
    while (reader->take_next_sample(&c_, &info_) == RC::RETCODE_OK)
      answered = answered || (info_.valid_data && c_.seq() == r_.seq());
    if (!answered || done_) return;
    if (sent_ > warmup_)
      rtt.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0_).count());
    if (sent_ < total_) return send();
    const std::lock_guard lock(m_);
    done_ = true;
    cv_.notify_all();
  }
  bool wait(std::chrono::seconds timeout) {
    std::unique_lock lock(m_);
    return cv_.wait_for(lock, timeout, [&] { return done_; });
  }

 private:
  int warmup_, total_, sent_ = 0;
  w::UtilisationReport r_;
  w::PeriodCommand c_;
  fdds::SampleInfo info_;
  Clock::time_point t0_;
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s ping|pong DOMAIN [SAMPLES] [WARMUP]\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  const auto domain = static_cast<fdds::DomainId_t>(std::stoi(argv[2]));
  const int samples = argc > 3 ? std::stoi(argv[3]) : 20000;
  const int warmup = argc > 4 ? std::stoi(argv[4]) : 2000;
  const bool listener = argc > 5 && std::string(argv[5]) == "listener";
  if (argc > 5 && !listener && std::string(argv[5]) != "wait") {
    std::fprintf(stderr, "%s: the 5th argument must be wait or listener, got '%s'\n", argv[0],
                 argv[5]);
    return 2;
  }

  auto* f = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pq;
  using fbsched::transport::detail::fastdds_loopback_xml;
  if (f->load_XML_profiles_string(fastdds_loopback_xml.data(), fastdds_loopback_xml.size()) !=
          RC::RETCODE_OK ||
      f->get_participant_qos_from_profile(
          std::string(fbsched::transport::detail::fastdds_loopback_profile), pq) !=
          RC::RETCODE_OK) {
    std::fprintf(stderr, "cannot load the loopback profile\n");
    return 2;
  }
  auto* p = f->create_participant(domain, pq);
  fdds::TypeSupport rep(new w::UtilisationReportPubSubType());
  fdds::TypeSupport cmd(new w::PeriodCommandPubSubType());
  rep->setName("fbsched::msg::UtilisationReport");
  cmd->setName("fbsched::msg::PeriodCommand");
  for (auto* t : {&rep, &cmd}) {
    (*t)->auto_fill_type_information(false);
    (*t)->auto_fill_type_object(false);
    t->register_type(p);
  }
  auto* rep_topic =
      p->create_topic("fbsched/bench/report", rep->getName(), fdds::TOPIC_QOS_DEFAULT);
  auto* cmd_topic =
      p->create_topic("fbsched/bench/command", cmd->getName(), fdds::TOPIC_QOS_DEFAULT);
  auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  auto* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataWriterQos wq = pub->get_default_datawriter_qos();
  qos(wq);
  wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
  fdds::DataReaderQos rq = sub->get_default_datareader_qos();
  qos(rq);
  const bool ping = mode == "ping";
  auto* writer = pub->create_datawriter(ping ? rep_topic : cmd_topic, wq);
  Pong pong_listener;
  Ping ping_listener(warmup, samples);
  pong_listener.writer = writer;
  ping_listener.writer = writer;
  fdds::DataReaderListener* l = nullptr;
  if (listener) l = ping ? static_cast<fdds::DataReaderListener*>(&ping_listener) : &pong_listener;
  auto* reader = sub->create_datareader(ping ? cmd_topic : rep_topic, rq, l,
                                        fdds::StatusMask::data_available());
  fdds::SampleInfo info;
  const eprosima::fastrtps::Duration_t wait(2, 0);

  if (!ping && listener)
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  if (!ping) {
    w::UtilisationReport in;
    w::PeriodCommand out;
    out.policy("ffs");
    for (;;) {
      if (!reader->wait_for_unread_message(wait)) continue;
      while (reader->take_next_sample(&in, &info) == RC::RETCODE_OK) {
        if (!info.valid_data) continue;
        out.executor_id(in.executor_id());
        out.seq(in.seq());
        out.periods(in.periods());
        out.report_wall_ns(in.wall_ns());
        writer->write(&out);
      }
    }
  }
  fdds::PublicationMatchedStatus pm;
  fdds::SubscriptionMatchedStatus sm;
  for (int i = 0; i < 2000; ++i) {
    writer->get_publication_matched_status(pm);
    reader->get_subscription_matched_status(sm);
    if (pm.current_count > 0 && sm.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  if (listener) {
    ping_listener.send();
    if (!ping_listener.wait(std::chrono::seconds(120))) {
      std::fprintf(stderr, "no answer within 120 s (%zu round trips done)\n",
                   ping_listener.rtt.size());
      return 1;
    }
    reader->set_listener(nullptr);
    auto& v = ping_listener.rtt;
    std::sort(v.begin(), v.end());
    std::printf("raw-fastdds-listener n=%zu median_us=%.1f p99_us=%.1f\n", v.size(),
                v[v.size() / 2], v[v.size() * 99 / 100]);
    p->delete_contained_entities();
    f->delete_participant(p);
    return 0;
  }
  w::UtilisationReport r;
  r.executor_id(1);
  r.measured_utilisation(0.85);
  r.periods({0.003, 0.004});
  w::PeriodCommand c;
  std::vector<double> rtt;
  for (int i = 1; i <= warmup + samples; ++i) {
    r.seq(static_cast<std::uint64_t>(i));
    const auto t0 = Clock::now();
    r.wall_ns(t0.time_since_epoch().count());
    writer->write(&r);
    bool answered = false;
    while (!answered) {
      if (!reader->wait_for_unread_message(wait)) {
        std::fprintf(stderr, "no answer to seq %d\n", i);
        return 1;
      }
      while (reader->take_next_sample(&c, &info) == RC::RETCODE_OK) {
        answered = answered || (info.valid_data && c.seq() == r.seq());
      }
    }
    if (i > warmup)
      rtt.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  std::sort(rtt.begin(), rtt.end());
  std::printf("raw-fastdds n=%zu median_us=%.1f p99_us=%.1f\n", rtt.size(), rtt[rtt.size() / 2],
              rtt[rtt.size() * 99 / 100]);
  p->delete_contained_entities();
  f->delete_participant(p);
  return 0;
}
