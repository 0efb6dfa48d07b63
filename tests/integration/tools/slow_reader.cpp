// SPDX-License-Identifier: Apache-2.0
// fbsched-test-slow-reader: a third-party reader that falls behind (issue 11
// point 4). It reads one topic with the documented reliable keep-all QoS
// (docs/topics.md, "QoS of a reader") but holds at most --max-samples samples
// per instance and takes one sample every --take-period seconds, so its cache
// is full almost at once and it acknowledges nothing more: a stuck reader.
//   --topic plant_output | job_events | plant_trace | invocation_record
// With --role, it is instead a peer that never completes its part:
//   mute-plant:  a plant that matches the executor and never answers (the
//                executor stays in its start-up handshake);
//   mute-logger: a logger that says `ready`, takes every trace sample and
//                never says `stopped` (the executor waits for it at the end).
// Prints `@matched TOPIC N` when its reader has matched N writers, `@data
// TOPIC` when the first sample came, and the number taken on exit; stops on
// SIGINT or SIGTERM.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <optional>
#include <thread>

#include "fbsched/component/main.hpp"
#include "fbsched/node/status.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop(int) {
  g_stop.store(true);
}

using namespace fbsched;

template <transport::Message T>
int read_slowly(transport::Participant& p, const std::string& topic, double period,
                std::int32_t max_samples) {
  auto q = p.qos().for_topic(topic);
  q.history = transport::History::keep_all;
  q.max_samples = max_samples;
  std::atomic<bool> data{false};
  transport::ReaderOptions options;
  options.on_data_available = [&data] { data.store(true); };
  auto reader = p.create_reader<T>(topic, q, std::move(options));
  bool said_data = false;
  std::vector<transport::Sample<T>> buf;
  std::int32_t matched = 0;
  std::uint64_t taken = 0;
  auto next = std::chrono::steady_clock::now();
  while (!g_stop.load()) {
    if (const auto m = reader.matched_count(); m != matched) {
      matched = m;
      std::printf("@matched %s %d\n", topic.c_str(), m);
      std::fflush(stdout);
    }
    if (!said_data && data.load()) {
      said_data = true;
      std::printf("@data %s\n", topic.c_str());
      std::fflush(stdout);
    }
    if (std::chrono::steady_clock::now() >= next) {
      buf.clear();
      if (reader.take(buf, 1) > 0) ++taken;
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(period));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf("taken %llu\n", static_cast<unsigned long long>(taken));
  return 0;
}

int mute_plant(transport::Participant& p) {
  node::StatusReporter status(p, "plant", msg::ComponentKind::plant, node::SteadyClock::instance(),
                              true);
  auto requests = p.create_reader<msg::PlantSampleRequest>(transport::topics::plant_sample_request);
  auto actuations = p.create_reader<msg::ActuatorCommand>(transport::topics::actuator_command);
  auto outputs = p.create_writer<msg::PlantOutput>(transport::topics::plant_output);
  auto trace = p.create_writer<msg::PlantTrace>(transport::topics::plant_trace);  // for the logger
  status.set(msg::ComponentState::ready, 0.0, "mute");
  std::vector<transport::Sample<msg::PlantSampleRequest>> buf;
  std::uint64_t requests_seen = 0;
  while (!g_stop.load()) {
    buf.clear();
    if (requests.take(buf) > 0 && requests_seen == 0) {
      std::printf("@request %llu\n", static_cast<unsigned long long>(buf.front().data.seq));
      std::fflush(stdout);
    }
    requests_seen += buf.size();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  (void)actuations;
  (void)outputs;
  (void)trace;
  return 0;
}

int mute_logger(transport::Participant& p) {
  node::StatusReporter status(p, "logger", msg::ComponentKind::logger,
                              node::SteadyClock::instance(), true);
  auto inv = p.create_reader<msg::InvocationRecord>(transport::topics::invocation_record);
  auto win = p.create_reader<msg::JobStatistics>(transport::topics::job_statistics);
  auto jobs = p.create_reader<msg::JobEventBatch>(transport::topics::job_events);
  auto trace = p.create_reader<msg::PlantTrace>(transport::topics::plant_trace);
  auto time = p.create_reader<msg::TimeControl>(transport::topics::time_control);
  while (!g_stop.load() && (inv.matched_count() == 0 || win.matched_count() == 0 ||
                            jobs.matched_count() == 0 || time.matched_count() == 0))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  status.set(msg::ComponentState::ready, 0.0, "mute");
  std::vector<transport::Sample<msg::InvocationRecord>> a;
  std::vector<transport::Sample<msg::JobStatistics>> b;
  std::vector<transport::Sample<msg::JobEventBatch>> c;
  std::vector<transport::Sample<msg::PlantTrace>> d;
  std::vector<transport::Sample<msg::TimeControl>> e;
  while (!g_stop.load()) {
    a.clear(), b.clear(), c.clear(), d.clear(), e.clear();
    inv.take(a), win.take(b), jobs.take(c), trace.take(d), time.take(e);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return 0;
}

int body(const component::Cli& a) {
  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  auto p = component::make_participant(a, a.get("--id").value_or("slow-reader"));
  const std::string role = a.get("--role").value_or("reader");
  if (role == "mute-plant") return mute_plant(p);
  if (role == "mute-logger") return mute_logger(p);
  const double period = a.number("--take-period", 0.001, 3600).value_or(1.0);
  const auto max_samples = static_cast<std::int32_t>(a.uint("--max-samples", 1 << 20).value_or(16));
  const std::string topic = "fbsched/" + a.get("--topic").value_or("plant_output");
  if (topic == transport::topics::plant_output)
    return read_slowly<msg::PlantOutput>(p, topic, period, max_samples);
  if (topic == transport::topics::job_events)
    return read_slowly<msg::JobEventBatch>(p, topic, period, max_samples);
  if (topic == transport::topics::plant_trace)
    return read_slowly<msg::PlantTrace>(p, topic, period, max_samples);
  if (topic == transport::topics::invocation_record)
    return read_slowly<msg::InvocationRecord>(p, topic, period, max_samples);
  std::fprintf(stderr, "fbsched-test-slow-reader: --topic: unknown topic '%s'\n", topic.c_str());
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  auto cli = fbsched::component::component_cli(
      "fbsched-test-slow-reader", "A reader that falls behind, or a mute peer (a test tool).");
  cli.option("--topic", "NAME", "plant_output, job_events, plant_trace or invocation_record")
      .option("--take-period", "S", "take one sample every S seconds (default 1)")
      .option("--max-samples", "N", "samples held per instance (default 16)")
      .option("--role", "R", "reader (default), mute-plant or mute-logger");
  return fbsched::component::guarded_main(cli, argc, argv, [&] { return body(cli); });
}
