// SPDX-License-Identifier: Apache-2.0
// The other process of the transport contract tests: writes (or fails) as
// told on its command line and reports on stdout, one line per fact, so the
// test can assert on it. Exit codes: 0 done, 2 set-up error (message on stderr).
//
//   fbsched_transport_peer --dds-vendor V --dds-domain D --role ROLE --topic T [options]

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fbsched/transport/transport.hpp>
#include <iostream>
#include <map>
#include <string>
#include <thread>

namespace tr = fbsched::transport;
namespace msg = fbsched::msg;
using namespace std::chrono_literals;

namespace {

void say(const std::string& line) {
  std::cout << line << std::endl;  // flush: the test reads line by line
}

void print_event(const tr::StatusEvent& e) {
  say("EVENT " + std::string(tr::to_string(e.kind)) + " " + std::string(tr::to_string(e.policy)));
}

// A writer's match says nothing about the remote reader's side, and under
// load a volatile Cyclone reader has missed samples that a Fast DDS writer sent
// right after both sides reported the match. So the writer sends probes
// (executor_id 0) until the test, having received one, answers GO on stdin.
template <class W, class T>
void probe_until_go(W& writer, T probe) {
  say("MATCHED");
  probe.executor_id = 0;
  for (;;) {
    (void)writer.write(probe);
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (poll(&p, 1, 50) > 0) break;
  }
  std::string line;
  if (!std::getline(std::cin, line) || line != "GO")
    throw tr::TransportError("no GO from the test");
}

[[noreturn]] void idle() {
  // Stay alive (the writer must keep serving retransmissions and late
  // joiners) until the test kills the process group.
  for (;;) std::this_thread::sleep_for(1s);
}

struct Args {
  std::string role, topic, qos_profile;
  int count = 1, keys = 1;
};

int run(std::vector<std::string> argv) {
  auto targs = tr::extract_transport_args(argv);
  Args a;
  for (std::size_t i = 0; i + 1 < argv.size(); i += 2) {
    const std::string& k = argv[i];
    const std::string& v = argv[i + 1];
    if (k == "--role")
      a.role = v;
    else if (k == "--topic")
      a.topic = v;
    else if (k == "--count")
      a.count = std::stoi(v);
    else if (k == "--keys")
      a.keys = std::stoi(v);
    else if (k == "--qos-profile")
      a.qos_profile = v;
    else
      throw tr::TransportError("unknown option " + k);
  }
  auto opts = tr::participant_options(targs, std::nullopt, "fbsched-test-peer");
  // Resolve the profile before any DDS entity exists: a bad name fails fast.
  const tr::QosProfile named =
      a.qos_profile.empty() ? tr::QosProfile{} : opts.qos->profile(a.qos_profile);
  tr::Participant participant(opts);
  say("PARTICIPANT " + participant.vendor());

  if (a.role == "keyed") {
    // Composite key (executor, loop): keys x count samples, payload tied to the key.
    tr::QosProfile q;
    q.history = tr::History::keep_all;
    auto w = participant.create_writer<msg::ActuatorCommand>(a.topic, q);
    if (!w.wait_for_matched(1, 10s)) throw tr::TransportError("no reader matched");
    probe_until_go(w, msg::ActuatorCommand{});
    for (int s = 1; s <= a.count; ++s) {
      for (int k = 0; k < a.keys; ++k) {
        msg::ActuatorCommand c;
        c.executor_id = static_cast<std::uint32_t>(k / 4 + 1);
        c.loop_id = static_cast<std::uint32_t>(k % 4 + 1);
        c.seq = static_cast<std::uint64_t>(s);
        c.u = {c.executor_id * 100.0 + c.loop_id, static_cast<double>(s)};
        if (auto st = w.write(c); !st) throw tr::TransportError(st.message());
      }
    }
    say("WRITTEN");
    idle();
  }
  if (a.role == "late") {
    // Transient-local commands for `keys` executors, written before any reader exists.
    auto w = participant.create_writer<msg::PeriodCommand>(a.topic, opts.qos->profile("command"));
    for (int s = 1; s <= a.count; ++s) {
      for (int k = 1; k <= a.keys; ++k) {
        msg::PeriodCommand c;
        c.executor_id = static_cast<std::uint32_t>(k);
        c.seq = static_cast<std::uint64_t>(s);
        c.periods = {0.001 * k, 0.002 * s};
        c.policy = "test-" + std::to_string(k);
        if (auto st = w.write(c); !st) throw tr::TransportError(st.message());
      }
    }
    say("WRITTEN");
    idle();
  }
  if (a.role == "stream") {
    // The transport's reliable keep-all contract: fbsched's lockstep writers keep
    // only their last 64 per instance (writer_depth), which an unpaced burst of
    // thousands overruns by design (docs/topics.md, "Slow and stuck readers").
    tr::QosProfile q = opts.qos->profile("lockstep");  // reliable, keep_all
    q.writer_depth = 0;
    auto w = participant.create_writer<msg::UtilisationReport>(a.topic, q);
    if (!w.wait_for_matched(1, 10s)) throw tr::TransportError("no reader matched");
    probe_until_go(w, msg::UtilisationReport{});
    for (int i = 0; i < a.count; ++i) {
      msg::UtilisationReport r;
      r.executor_id = static_cast<std::uint32_t>(i % a.keys + 1);
      r.seq = static_cast<std::uint64_t>(i / a.keys + 1);
      r.measured_utilisation = 0.5;
      r.periods = {0.003, 0.004};
      if (auto st = w.write(r); !st) throw tr::TransportError(st.message());
    }
    say("WRITTEN");
    idle();
  }
  if (a.role == "bounds") {
    tr::QosProfile q;  // reliable, volatile
    auto w = participant.create_writer<msg::PeriodCommand>(a.topic, q);
    if (!w.wait_for_matched(1, 10s)) throw tr::TransportError("no reader matched");
    probe_until_go(w, msg::PeriodCommand{});
    msg::PeriodCommand c;
    c.executor_id = 1;
    c.seq = 1;
    c.periods.assign(msg::kMaxTasks + 1, 0.004);
    auto st = w.write(c);
    say(std::string("SEQUENCE ") +
        (st.code() == tr::Errc::bound_exceeded ? "rejected " : "accepted ") + st.message());
    c.seq = 2;
    c.periods.assign(msg::kMaxTasks, 0.004);
    c.policy.assign(msg::kMaxName + 1, 'x');
    st = w.write(c);
    say(std::string("STRING ") +
        (st.code() == tr::Errc::bound_exceeded ? "rejected " : "accepted ") + st.message());
    c.seq = 3;  // exactly at both bounds: must go through
    c.policy.assign(msg::kMaxName, 'x');
    st = w.write(c);
    say(std::string("AT_BOUND ") + (st.ok() ? "accepted" : "rejected " + st.message()));
    idle();
  }
  if (a.role == "heartbeat") {
    tr::QosProfile q;
    q.reliability = tr::Reliability::best_effort;
    q.deadline = 200ms;
    q.liveliness_lease = 500ms;
    auto w = participant.create_writer<msg::Heartbeat>(a.topic, q, {.on_event = print_event});
    if (!w.wait_for_matched(1, 10s)) throw tr::TransportError("no reader matched");
    say("BEATING");
    msg::Heartbeat h;
    h.component_id = "peer";
    for (;;) {
      ++h.count;
      (void)w.write(h);
      std::this_thread::sleep_for(50ms);
    }
  }
  if (a.role == "offer") {
    // Offers `named` and reports what the middleware says about the match.
    auto w = participant.create_writer<msg::Heartbeat>(a.topic, named, {.on_event = print_event});
    say("OFFERING");
    idle();
  }
  if (a.role == "check") {
    say("OK");  // set-up succeeded (used by the bad-input tests)
    return 0;
  }
  throw tr::TransportError("unknown role '" + a.role + "'");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::exception& e) {
    std::cerr << "fbsched_transport_peer: error: " << e.what() << '\n';
    return 2;
  }
}
