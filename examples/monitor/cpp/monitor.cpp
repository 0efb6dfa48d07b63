// SPDX-License-Identifier: Apache-2.0
// A minimal outside monitor of an fbsched run, in C++ on Fast DDS 2.9: it
// subscribes to every fbsched topic with the QoS of docs/topics.md, counts the
// samples of each, learns the end of the run from fbsched/time_control and
// prints the counts. Types come from idl/fbsched_msg.idl through fastddsgen
// (without -typeobject); nothing else of fbsched is used ("Integrate with
// fbsched" in docs/topics.md).
//
// usage: fbsched-monitor-cpp [--domain N] [--run-id ID] [--timeout S] [--linger S] [--late]
//   (the same options, output and exit status as the C monitor, ../c/monitor.c)
// Keep the traffic on loopback as fbsched does:
// FASTRTPS_DEFAULT_PROFILES_FILE=<fbsched>/deploy/dds/fastdds-loopback.xml (its
// participant profile is the default one).
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "fbsched_msgPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace m = fbsched::msg;
using RC = eprosima::fastrtps::types::ReturnCode_t;

enum class Profile { lockstep, report, command, trace, status, heartbeat, run_control };

// The reader side of each profile of deploy/qos/fbsched-qos.yaml. Reliability,
// durability, deadline and liveliness are what a writer is matched on; the
// history is the monitor's own choice: keep-all, so that a counting reader
// never overwrites a sample it has not taken yet.
fdds::DataReaderQos reader_qos(Profile p) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind =
      p == Profile::heartbeat ? fdds::BEST_EFFORT_RELIABILITY_QOS : fdds::RELIABLE_RELIABILITY_QOS;
  const bool durable = p == Profile::report || p == Profile::command || p == Profile::status ||
                       p == Profile::run_control;
  q.durability().kind =
      durable ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  // Fast DDS's default limits (10 instances) would refuse a fleet's samples.
  q.resource_limits().max_instances = 4096;
  q.resource_limits().max_samples_per_instance = 8192;
  q.resource_limits().max_samples = 4096 * 8192;
  if (p == Profile::heartbeat) q.deadline().period = eprosima::fastrtps::Duration_t(1, 0);
  if (p == Profile::report || p == Profile::command || p == Profile::heartbeat) {
    q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = eprosima::fastrtps::Duration_t(1, 0);
  }
  // Commands are written with exclusive ownership (a strength per scheduler): a
  // shared reader would not match. It gets the owner's (strongest live) commands.
  if (p == Profile::command) q.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
  q.data_sharing().off();  // stay on the loopback UDP transport
  // Acknowledge at once: a Cyclone DDS writer holds unacknowledged samples and
  // blocks (max_blocking, 1 s) when a slow Fast DDS reader lets them pile up.
  q.reliable_reader_qos().times.heartbeatResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  q.reliable_reader_qos().times.initialAcknackDelay = eprosima::fastrtps::Duration_t(0, 0);
  return q;
}

struct Component {
  std::uint64_t statuses = 0, heartbeats = 0;
  m::ComponentState last = m::STATE_STARTING;
};

struct Run {
  std::map<std::string, Component> components;
  std::optional<m::TimeControl> start, end;
  std::uint64_t job_event_entries = 0, trace_points = 0;
  // Reports and commands are keep-last 1 at the writer: a reader is sure to get
  // the newest one of each executor, not every one (docs/topics.md).
  std::uint64_t newest_report = 0, newest_command = 0, newest_batch = 0;
  // Plant trace points per (executor, loop), and the grid period.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::uint64_t, double>> loops;
};

struct Topic {
  std::string name;
  fdds::DataReader* reader = nullptr;
  std::uint64_t samples = 0, probes = 0;
  std::function<void(Topic&, Run&)> take;  // takes what arrived, counts it
};

// One typed topic: `probe` says whether a sample is a start-up probe (seq 0,
// resent until answered, so their number varies), `use` what else to note.
template <class PubSubType, class T>
Topic make_topic(fdds::DomainParticipant& p, fdds::Subscriber& sub, const std::string& name,
                 Profile profile, std::function<bool(const T&)> probe,
                 std::function<void(const T&, Run&)> use) {
  fdds::TypeSupport ts(new PubSubType());
  ts->auto_fill_type_information(false);  // Cyclone would ignore the reader otherwise
  ts->auto_fill_type_object(false);
  if (ts.register_type(&p) != RC::RETCODE_OK)
    throw std::runtime_error(name + ": cannot register type " + ts.get_type_name());
  fdds::Topic* topic = p.create_topic(name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!topic) throw std::runtime_error(name + ": cannot create the topic");
  Topic t;
  t.name = name;
  t.reader = sub.create_datareader(topic, reader_qos(profile));
  if (!t.reader) throw std::runtime_error(name + ": cannot create the reader");
  t.take = [probe, use](Topic& self, Run& run) {
    T sample;
    fdds::SampleInfo info;
    while (self.reader->take_next_sample(&sample, &info) == RC::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++self.samples;
      if (probe && probe(sample)) ++self.probes;
      if (use) use(sample, run);
    }
  };
  return t;
}

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

bool parse_number(const char* opt, const char* text, double lo, double hi, double& out) {
  char* end = nullptr;
  errno = 0;
  const double v = text ? std::strtod(text, &end) : 0.0;
  if (!text || errno != 0 || end == text || *end != '\0' || !(v >= lo && v <= hi)) {
    std::fprintf(stderr, "fbsched-monitor-cpp: %s: '%s' is not a number in %g..%g\n", opt,
                 text ? text : "", lo, hi);
    return false;
  }
  out = v;
  return true;
}

const char* state_name(m::ComponentState s) {
  static const char* const names[] = {"starting", "ready",   "running", "degraded",
                                      "stopping", "stopped", "failed"};
  const auto i = static_cast<unsigned>(s);
  return i < sizeof names / sizeof names[0] ? names[i] : "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  double domain = 0, timeout = 120, linger = 5;
  bool late = false;
  if (const char* env = std::getenv("FBSCHED_DDS_DOMAIN"); env && *env)
    if (!parse_number("FBSCHED_DDS_DOMAIN", env, 0, 232, domain)) return 2;
  std::string run_id;
  if (const char* env = std::getenv("FBSCHED_RUN_ID"); env) run_id = env;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (a == "--domain" || a == "--timeout" || a == "--linger") {
      double& out = a == "--domain" ? domain : a == "--timeout" ? timeout : linger;
      const double lo = a == "--timeout" ? 0.1 : 0, hi = a == "--domain" ? 232 : 86400;
      if (!parse_number(a.c_str(), v, lo, hi, out)) return 2;
      ++i;
    } else if (a == "--run-id") {
      if (!v || !*v || std::strlen(v) > 32) {
        std::fprintf(stderr, "fbsched-monitor-cpp: --run-id: expected an id of 1-32 characters\n");
        return 2;
      }
      run_id = v;
      ++i;
    } else if (a == "--late") {
      late = true;
    } else {
      std::fprintf(stderr,
                   "fbsched-monitor-cpp: unknown argument '%s'\n"
                   "usage: fbsched-monitor-cpp [--domain N] [--run-id ID] [--timeout S] "
                   "[--linger S] [--late]\n",
                   a.c_str());
      return 2;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // PARTICIPANT_QOS_DEFAULT is the default XML profile when one was loaded
  // (FASTRTPS_DEFAULT_PROFILES_FILE): fbsched's loopback-only configuration.
  fdds::DomainParticipant* participant = factory->create_participant(
      static_cast<fdds::DomainId_t>(domain), fdds::PARTICIPANT_QOS_DEFAULT);
  if (!participant) {
    std::fprintf(stderr, "fbsched-monitor-cpp: domain %g: cannot create the participant\n", domain);
    return 1;
  }
  const std::string partition = "fbsched.run." + (run_id.empty() ? std::string("*") : run_id);
  Run run;
  std::vector<Topic> topics;
  try {
    // Every endpoint of an fbsched run is in the partition fbsched.run.<run id>
    // (docs/topics.md): read there, or in every run's with the pattern.
    fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back(partition.c_str());
    fdds::Subscriber* sub = participant->create_subscriber(sub_qos);
    if (!sub) throw std::runtime_error("cannot create the subscriber");
    auto& s = *sub;
    auto& p = *participant;
    topics.push_back(make_topic<m::PlantSampleRequestPubSubType, m::PlantSampleRequest>(
        p, s, "fbsched/plant_sample_request", Profile::lockstep,
        [](const m::PlantSampleRequest& x) { return x.seq() == 0; }, nullptr));
    topics.push_back(make_topic<m::PlantOutputPubSubType, m::PlantOutput>(
        p, s, "fbsched/plant_output", Profile::lockstep,
        [](const m::PlantOutput& x) { return x.request_seq() == 0; }, nullptr));
    topics.push_back(make_topic<m::ActuatorCommandPubSubType, m::ActuatorCommand>(
        p, s, "fbsched/actuator_command", Profile::lockstep,
        [](const m::ActuatorCommand& x) { return x.seq() == 0; }, nullptr));
    topics.push_back(make_topic<m::UtilisationReportPubSubType, m::UtilisationReport>(
        p, s, "fbsched/utilisation_report", Profile::report,
        [](const m::UtilisationReport& x) { return x.seq() == 0; },
        [](const m::UtilisationReport& x, Run& r) {
          r.newest_report = std::max(r.newest_report, x.seq());
        }));
    topics.push_back(make_topic<m::PeriodCommandPubSubType, m::PeriodCommand>(
        p, s, "fbsched/period_command", Profile::command,
        [](const m::PeriodCommand& x) { return x.seq() == 0; },
        [](const m::PeriodCommand& x, Run& r) {
          r.newest_command = std::max(r.newest_command, x.seq());
        }));
    topics.push_back(make_topic<m::TrueExecutionTimesPubSubType, m::TrueExecutionTimes>(
        p, s, "fbsched/true_execution_times", Profile::report, nullptr, nullptr));
    // Trace primers carry seq (plant_trace: first) 2^64 - 1: one per trace writer before its
    // first sample, so that no reader starts the stream after its first samples
    // (docs/topics.md). Counted as probes, and not as entries.
    constexpr std::uint64_t kPrimer = std::numeric_limits<std::uint64_t>::max();
    topics.push_back(make_topic<m::JobStatisticsPubSubType, m::JobStatistics>(
        p, s, "fbsched/job_statistics", Profile::trace,
        [](const m::JobStatistics& x) { return x.seq() == kPrimer; }, nullptr));
    topics.push_back(make_topic<m::InvocationRecordPubSubType, m::InvocationRecord>(
        p, s, "fbsched/invocation_record", Profile::trace,
        [](const m::InvocationRecord& x) { return x.seq() == kPrimer; }, nullptr));
    topics.push_back(make_topic<m::JobEventBatchPubSubType, m::JobEventBatch>(
        p, s, "fbsched/job_events", Profile::trace,
        [](const m::JobEventBatch& x) { return x.seq() == kPrimer; },
        [](const m::JobEventBatch& x, Run& r) {
          if (x.seq() == kPrimer) return;
          r.job_event_entries += x.events().size();
          r.newest_batch = std::max(r.newest_batch, x.seq());
        }));
    topics.push_back(make_topic<m::PlantTracePubSubType, m::PlantTrace>(
        p, s, "fbsched/plant_trace", Profile::trace,
        [](const m::PlantTrace& x) { return x.first() == kPrimer; },
        [](const m::PlantTrace& x, Run& r) {
          if (x.first() == kPrimer) return;
          r.trace_points += x.outputs().size();
          auto& l = r.loops[{x.executor_id(), x.loop_id()}];
          l.first += x.outputs().size();
          l.second = x.grid_period();
        }));
    topics.push_back(make_topic<m::ComponentStatusPubSubType, m::ComponentStatus>(
        p, s, "fbsched/component_status", Profile::status, nullptr,
        [](const m::ComponentStatus& x, Run& r) {
          auto& c = r.components[x.component_id().to_string()];
          ++c.statuses;
          c.last = x.state();
        }));
    topics.push_back(make_topic<m::HeartbeatPubSubType, m::Heartbeat>(
        p, s, "fbsched/heartbeat", Profile::heartbeat, nullptr, [](const m::Heartbeat& x, Run& r) {
          ++r.components[x.component_id().to_string()].heartbeats;
        }));
    topics.push_back(make_topic<m::TimeControlPubSubType, m::TimeControl>(
        p, s, "fbsched/time_control", Profile::run_control, nullptr,
        [](const m::TimeControl& tc, Run& r) {
          if (tc.kind() == m::TIME_RUN_START) {
            r.start = tc;
            std::printf("monitor: run '%s' started by executor %u: horizon %g s, speed %g\n",
                        tc.run_id().c_str(), tc.executor_id(), tc.horizon(), tc.speed());
          } else if (tc.kind() == m::TIME_RUN_END || tc.kind() == m::TIME_RUN_ABORT) {
            r.end = tc;
            std::printf(
                "monitor: run '%s' %s at %g s: verdict %u, %llu invocations, %llu job "
                "events announced\n",
                tc.run_id().c_str(), tc.kind() == m::TIME_RUN_END ? "ended" : "aborted",
                tc.virtual_time(), tc.verdict(), static_cast<unsigned long long>(tc.invocations()),
                static_cast<unsigned long long>(tc.job_events()));
          }
          std::fflush(stdout);
        }));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fbsched-monitor-cpp: %s\n", e.what());
    participant->delete_contained_entities();
    factory->delete_participant(participant);
    return 1;
  }
  std::printf("monitor: listening on domain %g, partition %s, to %zu topics\n", domain,
              partition.c_str(), topics.size());
  std::fflush(stdout);

  auto find = [&](const std::string& name) -> Topic& {
    for (auto& t : topics)
      if (t.name == name) return t;
    throw std::logic_error("no topic " + name);
  };
  // The executor announces at the run end how many invocation records and job
  // events it sent: the volatile trace streams are complete when those arrived.
  // The plant's grid trace of each loop is complete when it covers the horizon
  // (one point per grid period from t = 0).
  auto traces_complete = [&] {
    const Topic& inv = find("fbsched/invocation_record");
    if (!run.end || inv.samples - inv.probes != run.end->invocations() ||
        run.job_event_entries != run.end->job_events() || run.loops.empty())
      return false;
    for (const auto& [key, l] : run.loops)
      if (l.second > 0 &&
          static_cast<double>(l.first) < std::round(run.end->virtual_time() / l.second))
        return false;
    return true;
  };
  // Every component seen has said it stopped (or failed): nothing more will come.
  auto components_final = [&] {
    if (run.components.empty()) return false;
    for (const auto& [id, c] : run.components)
      if (c.last != m::STATE_STOPPED && c.last != m::STATE_FAILED) return false;
    return true;
  };

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::optional<Clock::time_point> ended_at;
  const auto secs = [](double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  while (!g_stop) {
    for (auto& t : topics) t.take(t, run);
    const auto now = Clock::now();
    if (run.end && !ended_at) ended_at = now;
    if (ended_at && (late || traces_complete()) && components_final()) break;
    if (ended_at && now - *ended_at > secs(linger)) break;
    if (!ended_at && now - t0 > secs(timeout)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  for (const auto& t : topics)
    std::printf("topic %s samples %llu probes %llu\n", t.name.c_str(),
                static_cast<unsigned long long>(t.samples),
                static_cast<unsigned long long>(t.probes));
  std::printf("entries fbsched/job_events %llu\n",
              static_cast<unsigned long long>(run.job_event_entries));
  std::printf("entries fbsched/plant_trace %llu\n",
              static_cast<unsigned long long>(run.trace_points));
  std::printf("newest fbsched/utilisation_report %llu\n",
              static_cast<unsigned long long>(run.newest_report));
  std::printf("newest fbsched/period_command %llu\n",
              static_cast<unsigned long long>(run.newest_command));
  std::printf("newest fbsched/job_events %llu\n",
              static_cast<unsigned long long>(run.newest_batch));
  for (const auto& [id, c] : run.components)
    std::printf("component %s statuses %llu heartbeats %llu last %s\n", id.c_str(),
                static_cast<unsigned long long>(c.statuses),
                static_cast<unsigned long long>(c.heartbeats), state_name(c.last));
  participant->delete_contained_entities();
  factory->delete_participant(participant);

  int rc = 0;
  if (!run.start) {
    std::fprintf(stderr, "fbsched-monitor-cpp: no run start received on fbsched/time_control\n");
    rc = 1;
  }
  if (!run.end) {
    std::fprintf(stderr,
                 "fbsched-monitor-cpp: no run end received on fbsched/time_control within %g s\n",
                 timeout);
    rc = 1;
  } else if (!late && !traces_complete()) {
    std::fprintf(stderr,
                 "fbsched-monitor-cpp: incomplete: %llu of %llu invocation records, %llu of %llu "
                 "job events, %llu plant trace points of %zu loops\n",
                 static_cast<unsigned long long>(find("fbsched/invocation_record").samples -
                                                 find("fbsched/invocation_record").probes),
                 static_cast<unsigned long long>(run.end->invocations()),
                 static_cast<unsigned long long>(run.job_event_entries),
                 static_cast<unsigned long long>(run.end->job_events()),
                 static_cast<unsigned long long>(run.trace_points), run.loops.size());
    rc = 1;
  }
  return rc;
}
