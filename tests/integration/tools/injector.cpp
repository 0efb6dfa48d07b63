// SPDX-License-Identifier: Apache-2.0
// fbsched-test-injector: publishes malformed period commands while a real
// scheduler runs, to check that the executor rejects, counts and never
// applies them. For every report whose seq is a multiple of --every (up to
// --count reports) it sends 9 bad commands:
//   NaN, +inf, 0, negative, above-h_max and below-h_min (a valid-looking
//   0.8 h_min, issue 10) periods (with the report's seq),
//   a stale seq (seq - 2), a duplicate of the real command for seq - 1,
//   and a valid-looking command for another executor id.
// 8 of them count as rejected, 1 as foreign. They claim to come from --as
// (default "scheduler": without DDS Security the sender id is only a claim).
//
// --forge-run-control RUN_ID instead sends nothing but forged run control: a
// TIME_RUN_ABORT for the executor every 50 ms, naming run RUN_ID (issue 10).
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <thread>

#include "fbsched/component/main.hpp"
#include "fbsched/node/status.hpp"

namespace {
// A test tool, not a node: it loops until its signal.
std::atomic<bool> g_stop{false};
extern "C" void on_stop(int) {
  g_stop.store(true);
}

// Forged run control: what stopped runs before run ids (issue 10).
int forge(const fbsched::component::Cli& a, fbsched::transport::Participant& participant,
          std::uint32_t id, const std::string& run_id) {
  using namespace fbsched;
  node::StatusReporter status(participant, a.get("--id").value_or("forger"),
                              msg::ComponentKind::other, node::SteadyClock::instance(), true);
  auto time = participant.create_writer<msg::TimeControl>(transport::topics::time_control);
  status.set(msg::ComponentState::ready, 0.0);
  std::uint64_t sent = 0;
  while (!g_stop.load()) {
    msg::TimeControl tc;
    tc.executor_id = id;
    tc.kind = msg::TimeControlKind::run_abort;
    tc.seq = sent;
    tc.run_id = run_id;
    tc.message = "forged abort";
    if (time.write(tc)) ++sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::printf("forged %llu run aborts\n", static_cast<unsigned long long>(sent));
  status.set(msg::ComponentState::stopped, 0.0);
  return 0;
}

int body(const fbsched::component::Cli& a) {
  using namespace fbsched;
  using namespace fbsched::component;
  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  const auto id = static_cast<std::uint32_t>(a.uint("--executor-id", UINT32_MAX).value_or(1));
  const auto every = a.uint("--every").value_or(10);
  const auto count = a.uint("--count").value_or(10);
  const auto from = a.uint("--from").value_or(3);
  const double h_max = a.number("--h-max", 1e-9, 1e3).value_or(0.007);
  const double h_min = a.number("--h-min", 1e-9, 1e3).value_or(0.0006);
  const std::string as = a.get("--as").value_or("scheduler");
  auto participant = make_participant(a, a.get("--id").value_or("injector"));
  if (const auto forged = a.get("--forge-run-control")) return forge(a, participant, id, *forged);
  node::StatusReporter status(participant, a.get("--id").value_or("injector"),
                              msg::ComponentKind::other, node::SteadyClock::instance(), true);
  // Deep reader histories: a keep-last-1 reader would miss reports (and so targets) when it lags.
  auto deep = [&](std::string_view topic) {
    auto q = participant.qos().for_topic(topic);
    q.depth = 256;
    return q;
  };
  auto reports = participant.create_reader<msg::UtilisationReport>(
      transport::topics::utilisation_report, deep(transport::topics::utilisation_report));
  auto real = participant.create_reader<msg::PeriodCommand>(
      transport::topics::period_command, deep(transport::topics::period_command));
  // A keep-last-1 writer would overwrite its own burst before sending it.
  auto qos = participant.qos().for_topic(transport::topics::period_command);
  qos.depth = 64;
  auto commands =
      participant.create_writer<msg::PeriodCommand>(transport::topics::period_command, qos);
  status.set(msg::ComponentState::ready, 0.0);

  std::map<std::uint64_t, msg::PeriodCommand> seen;  // real commands by seq
  std::vector<transport::Sample<msg::UtilisationReport>> rbuf;
  std::vector<transport::Sample<msg::PeriodCommand>> cbuf;
  std::uint64_t targeted = 0, sent = 0;
  const auto send = [&](msg::PeriodCommand c) {
    c.policy = "injector";
    c.scheduler_id = as;
    if (auto st = commands.write(c); st) ++sent;
  };
  while (!g_stop.load()) {
    (void)reports.wait_for_data(std::chrono::milliseconds(20));
    cbuf.clear();
    real.take(cbuf);
    for (auto& s : cbuf)
      if (s.info.valid_data && s.data.policy != "injector") seen[s.data.seq] = s.data;
    rbuf.clear();
    reports.take(rbuf);
    for (const auto& s : rbuf) {
      const auto& r = s.data;
      if (!s.info.valid_data || r.executor_id != id || targeted >= count ||
          r.seq < std::max<std::uint64_t>(from, 3) || r.seq % every != 0)
        continue;
      ++targeted;
      msg::PeriodCommand c;
      c.executor_id = id;
      c.seq = r.seq;
      for (double bad :
           {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 0.0,
            -0.003, 10.0 * h_max, 0.8 * h_min}) {
        c.periods.assign(r.periods.size(), 0.003);
        c.periods[0] = bad;
        send(c);
      }
      c.periods = r.periods;
      c.seq = r.seq - 2;  // stale
      send(c);
      if (const auto it = seen.find(r.seq - 1); it != seen.end()) {
        send(it->second);  // duplicate of the real, already applied command
      } else {
        c.seq = r.seq - 1;
        send(c);
      }
      c.seq = r.seq;
      c.executor_id = id + 1;  // another executor's instance
      send(c);
      std::printf("injected 9 commands for report %llu\n", static_cast<unsigned long long>(r.seq));
      std::fflush(stdout);
    }
  }
  status.set(msg::ComponentState::stopped, 0.0, std::to_string(sent) + " commands injected");
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  auto cli = fbsched::component::component_cli(
      "fbsched-test-injector",
      "Publishes malformed period commands while a real scheduler runs (a test tool).");
  cli.option("--executor-id", "N", "the executor to attack (default 1)")
      .option("--from", "SEQ", "first report seq to answer (default 3)")
      .option("--every", "K", "answer reports whose seq is a multiple of K (default 10)")
      .option("--count", "N", "answer at most N reports (default 10)")
      .option("--h-max", "S", "the scenario's largest period h_max (default 0.007)")
      .option("--h-min", "S", "the first task's h_min (default 0.0006, paper.yaml's tau1)")
      .option("--as", "ID", "the scheduler id the commands claim (default scheduler)")
      .option("--forge-run-control", "RUN_ID",
              "send only forged run aborts naming run RUN_ID, every 50 ms");
  return fbsched::component::guarded_main(cli, argc, argv, [&] { return body(cli); });
}
