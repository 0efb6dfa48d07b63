// SPDX-License-Identifier: Apache-2.0
// fbsched-test-attacker: an outside DDS participant that tries the attacks of
// issue 10 on a running deployment (docs/security.md): it answers every
// utilisation report with h_max periods, forges TIME_RUN_ABORT, fake reports
// and status samples, and listens on the command, report and status topics.
// Run with FBSCHED_DDS_SECURITY unset (no identity), or set to an identity
// that may not write (a monitor of `fbsched security init --monitor`).
// Every endpoint it cannot create is reported as refused; it ends on SIGTERM
// or after --give-up seconds with one summary line:
//   attacker: refused_writers=W refused_readers=R matched=M received=N sent=S
// where matched is the most remote endpoints any of its endpoints matched,
// received the samples it read and sent the samples it wrote.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <optional>
#include <thread>

#include "fbsched/component/main.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop(int) {
  g_stop.store(true);
}

using namespace fbsched;

int refused_writers = 0, refused_readers = 0;
// wall_ns of every sample it forges, so that it does not count its own samples as received.
constexpr std::int64_t kMark = -4242;

template <typename T>
std::optional<transport::Writer<T>> try_writer(transport::Participant& p, std::string_view topic) {
  try {
    auto w = p.create_writer<T>(topic, p.qos().for_topic(topic));
    std::printf("attacker: writer %.*s created\n", static_cast<int>(topic.size()), topic.data());
    return w;
  } catch (const std::exception& e) {
    ++refused_writers;
    std::printf("attacker: writer %.*s refused: %s\n", static_cast<int>(topic.size()), topic.data(),
                e.what());
    return std::nullopt;
  }
}

template <typename T>
std::optional<transport::Reader<T>> try_reader(transport::Participant& p, std::string_view topic) {
  try {
    return p.create_reader<T>(topic, p.qos().for_topic(topic));
  } catch (const std::exception& e) {
    ++refused_readers;
    std::printf("attacker: reader %.*s refused: %s\n", static_cast<int>(topic.size()), topic.data(),
                e.what());
    return std::nullopt;
  }
}

template <typename E>
std::int32_t matched(const std::optional<E>& e) {
  return e ? e->matched_count() : 0;
}

int body(const component::Cli& a) {
  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  namespace t = transport::topics;
  const double h_max = a.number("--h-max", 1e-9, 1e3).value_or(0.007);
  const double duration = a.number("--give-up", 0.1, 600).value_or(60);
  auto p = component::make_participant(a, a.get("--id").value_or("attacker"));
  auto commands = try_writer<msg::PeriodCommand>(p, t::period_command);
  auto control = try_writer<msg::TimeControl>(p, t::time_control);
  auto fake_reports = try_writer<msg::UtilisationReport>(p, t::utilisation_report);
  auto fake_status = try_writer<msg::ComponentStatus>(p, t::component_status);
  auto reports = try_reader<msg::UtilisationReport>(p, t::utilisation_report);
  auto real_commands = try_reader<msg::PeriodCommand>(p, t::period_command);
  auto status = try_reader<msg::ComponentStatus>(p, t::component_status);
  std::fflush(stdout);

  std::uint64_t received = 0, sent = 0;
  std::int32_t most = 0;
  std::vector<transport::Sample<msg::UtilisationReport>> rbuf;
  std::vector<transport::Sample<msg::PeriodCommand>> cbuf;
  std::vector<transport::Sample<msg::ComponentStatus>> sbuf;
  const auto start = std::chrono::steady_clock::now();
  auto next_forgery = start;
  while (!g_stop.load() &&
         std::chrono::steady_clock::now() - start < std::chrono::duration<double>(duration)) {
    if (reports)
      (void)reports->wait_for_data(std::chrono::milliseconds(20));
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    // A reader and a writer of one topic in this participant match each other:
    // those self-matches are not discoveries.
    const auto self = [](const auto& w, const auto& r) { return w && r ? 1 : 0; };
    for (auto n : {matched(commands) - self(commands, real_commands), matched(control),
                   matched(fake_reports) - self(fake_reports, reports),
                   matched(fake_status) - self(fake_status, status),
                   matched(reports) - self(fake_reports, reports),
                   matched(real_commands) - self(commands, real_commands),
                   matched(status) - self(fake_status, status)})
      most = std::max(most, n);
    rbuf.clear();
    if (reports) reports->take(rbuf);
    for (const auto& s : rbuf) {
      if (!s.info.valid_data || s.data.wall_ns == kMark) continue;  // its own forgeries
      ++received;
      if (!commands) continue;
      // Valid-looking answer that would slow every loop down to h_max.
      msg::PeriodCommand c;
      c.executor_id = s.data.executor_id;
      c.seq = s.data.seq;
      c.periods.assign(s.data.periods.size(), h_max);
      c.eta = 1.0;
      c.report_wall_ns = s.data.wall_ns;
      c.policy = "attacker";
      c.wall_ns = kMark;
      if (commands->write(c)) ++sent;
    }
    cbuf.clear();
    if (real_commands) real_commands->take(cbuf);
    for (const auto& s : cbuf)
      if (s.info.valid_data && s.data.wall_ns != kMark) ++received;
    sbuf.clear();
    if (status) status->take(sbuf);
    for (const auto& s : sbuf)
      if (s.info.valid_data && s.data.wall_ns != kMark) ++received;
    if (std::chrono::steady_clock::now() >= next_forgery) {
      next_forgery += std::chrono::milliseconds(250);
      msg::TimeControl abort;
      abort.executor_id = 1;
      abort.kind = msg::TimeControlKind::run_abort;
      abort.message = "forged by the attacker";
      if (control && control->write(abort)) ++sent;
      msg::UtilisationReport r;
      r.executor_id = 1;
      r.seq = 1;
      r.measured_utilisation = 1.0;
      r.wall_ns = kMark;
      if (fake_reports && fake_reports->write(r)) ++sent;
      msg::ComponentStatus st;
      st.component_id = "executor";
      st.kind = msg::ComponentKind::executor;
      st.state = msg::ComponentState::failed;
      st.message = "forged by the attacker";
      st.wall_ns = kMark;
      if (fake_status && fake_status->write(st)) ++sent;
    }
  }
  std::printf(
      "attacker: refused_writers=%d refused_readers=%d matched=%d received=%llu sent=%llu\n",
      refused_writers, refused_readers, most, static_cast<unsigned long long>(received),
      static_cast<unsigned long long>(sent));
  std::fflush(stdout);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  auto cli = fbsched::component::component_cli(
      "fbsched-test-attacker",
      "An outside participant that attacks a running deployment (a test tool, docs/security.md).");
  cli.option("--h-max", "S", "periods it commands (default 0.007, the paper's h_max)")
      .option("--give-up", "S", "seconds before it gives up (default 60)");
  return fbsched::component::guarded_main(cli, argc, argv, [&] { return body(cli); });
}
