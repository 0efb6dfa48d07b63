// SPDX-License-Identifier: Apache-2.0
// Round trip of a report/command pair through fbsched's transport API:
// ping writes a UtilisationReport, pong answers with the PeriodCommand of the
// same seq, ping measures the time until it arrives.
//
//   transport_pingpong --mode pong --dds-vendor V --dds-domain D
//   transport_pingpong --mode ping --dds-vendor V --dds-domain D [--samples N] [--warmup N]
// ping prints: "fbsched <ping-vendor>-><pong-vendor> n=N median_us=X p99_us=Y".

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fbsched/transport/transport.hpp>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace tr = fbsched::transport;
namespace msg = fbsched::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// Same QoS as the raw Fast DDS baseline: reliable, volatile, keep-last 1.
tr::QosProfile bench_qos() {
  tr::QosProfile q;
  q.name = "bench";
  return q;
}

int run(std::vector<std::string> args) {
  auto targs = tr::extract_transport_args(args);
  std::string mode = "ping";
  int samples = 20000, warmup = 2000;
  for (std::size_t i = 0; i + 1 < args.size(); i += 2) {
    if (args[i] == "--mode")
      mode = args[i + 1];
    else if (args[i] == "--samples")
      samples = std::stoi(args[i + 1]);
    else if (args[i] == "--warmup")
      warmup = std::stoi(args[i + 1]);
    else
      throw tr::TransportError("unknown option " + args[i]);
  }
  tr::Participant p(tr::participant_options(targs, std::nullopt, "fbsched-bench-" + mode));
  if (mode == "pong") {
    auto reports = p.create_reader<msg::UtilisationReport>("fbsched/bench/report", bench_qos());
    auto commands = p.create_writer<msg::PeriodCommand>("fbsched/bench/command", bench_qos());
    std::vector<tr::Sample<msg::UtilisationReport>> in;
    msg::PeriodCommand c;
    c.policy = "ffs";
    for (;;) {
      if (!reports.wait_for_data(1s)) continue;
      in.clear();
      reports.take(in);
      for (const auto& s : in) {
        c.executor_id = s.data.executor_id;
        c.seq = s.data.seq;
        c.periods = s.data.periods;
        c.report_wall_ns = s.data.wall_ns;
        (void)commands.write(c);
      }
    }
  }
  auto reports = p.create_writer<msg::UtilisationReport>("fbsched/bench/report", bench_qos());
  auto commands = p.create_reader<msg::PeriodCommand>("fbsched/bench/command", bench_qos());
  if (!reports.wait_for_matched(1, 20s) || !commands.wait_for_matched(1, 20s)) {
    throw tr::TransportError("pong did not match within 20 s");
  }
  std::this_thread::sleep_for(200ms);  // let the pong side finish matching too
  msg::UtilisationReport r;
  r.executor_id = 1;
  r.measured_utilisation = 0.85;
  r.periods = {0.003, 0.004};
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(samples));
  std::vector<tr::Sample<msg::PeriodCommand>> in;
  for (int i = 1; i <= warmup + samples; ++i) {
    r.seq = static_cast<std::uint64_t>(i);
    const auto t0 = Clock::now();
    r.wall_ns = t0.time_since_epoch().count();
    if (auto s = reports.write(r); !s) throw tr::TransportError(s.message());
    bool answered = false;
    while (!answered) {
      if (!commands.wait_for_data(2s))
        throw tr::TransportError("no answer to seq " + std::to_string(i));
      in.clear();
      commands.take(in);
      for (const auto& c : in) answered = answered || c.data.seq == r.seq;
    }
    const auto t1 = Clock::now();
    if (i > warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  const double median = rtt_us[rtt_us.size() / 2];
  const double p99 = rtt_us[rtt_us.size() * 99 / 100];
  std::printf("fbsched vendor=%s n=%zu median_us=%.1f p99_us=%.1f\n", p.vendor().c_str(),
              rtt_us.size(), median, p99);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::exception& e) {
    std::cerr << "transport_pingpong: error: " << e.what() << '\n';
    return 2;
  }
}
