// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: command and report validation. The input drives a sequence
// of wire messages, as a hostile or broken peer could send them:
//   - UtilisationReport and TrueExecutionTimes into the scheduler host (what the
//     scheduler node does with each sample: IDL bound checks, wire::from_msg,
//     SchedulerHost::on_report / on_truth), with every decision it makes sent
//     back through the executor's checks;
//   - PeriodCommand into the executor's command acceptance (bound checks,
//     wire::from_msg, CommandAcceptance::offer and resolve).
// Invariant: a command the executor accepts has one finite period per control
// task, each in [1 ns, h_max].
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "fbsched/sched/host.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/acceptance.hpp"
#include "fbsched/wire/wire.hpp"
#include "validate.hpp"  // src/transport/src

namespace {

using fbsched::transport::TypeId;
namespace msg = fbsched::msg;

std::vector<double> periods(FuzzedDataProvider& in) {
  std::vector<double> v(in.ConsumeIntegralInRange<std::size_t>(0, msg::kMaxTasks + 2));
  for (double& h : v) {
    // Mostly plausible periods, sometimes anything at all (NaN, inf, negative).
    h = in.ConsumeBool() ? in.ConsumeFloatingPointInRange(1e-6, 0.02)
                         : in.ConsumeFloatingPoint<double>();
  }
  return v;
}

void check_accepted(const fbsched::sim::Command& c, const std::vector<double>& h_max) {
  if (c.periods.size() != h_max.size()) std::abort();
  for (std::size_t k = 0; k < c.periods.size(); ++k)
    if (!std::isfinite(c.periods[k]) || c.periods[k] < 1e-9 ||
        c.periods[k] > h_max[k] * (1 + 1e-12))
      std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  static const auto registry = fbsched::sched::PolicyRegistry::builtin();
  const char* names[] = {"open", "ideal", "ffs"};
  fbsched::sched::PolicySpec spec;
  spec.name = names[in.ConsumeIntegralInRange(0, 2)];
  const std::size_t control = in.ConsumeIntegralInRange<std::size_t>(1, 4);
  for (std::size_t k = 0; k < control; ++k)
    spec.h_max.push_back(in.ConsumeFloatingPointInRange(1e-5, 1.0));
  fbsched::sched::SchedulerHost host(registry, spec);
  fbsched::sim::AcceptanceSettings settings;
  settings.realtime = in.ConsumeBool();
  settings.fallback_after = in.ConsumeIntegralInRange<std::uint32_t>(1, 8);
  fbsched::sim::CommandAcceptance accept(spec.h_max, settings);
  std::uint64_t report_seq = 0;

  std::vector<fbsched::sched::Decision> decisions;
  while (in.remaining_bytes() > 0) {
    fbsched::sim::Answer answer;
    const auto offer = [&](const msg::PeriodCommand& m) {
      if (!fbsched::transport::detail::validate(TypeId::period_command, &m).ok()) return;
      const auto cmd = fbsched::wire::from_msg(m);
      if (!cmd) return;  // a probe answer
      if (const auto why = accept.offer(*cmd, report_seq); !why) {
        check_accepted(*cmd, spec.h_max);
        if (!answer.command) answer.command = *cmd;
      } else {
        answer.rejected = true;
      }
    };
    switch (in.ConsumeIntegralInRange(0, 3)) {
      case 0: {  // a report to the scheduler
        msg::UtilisationReport r;
        r.executor_id = in.ConsumeIntegralInRange<std::uint32_t>(0, 3);
        r.seq = in.ConsumeIntegral<std::uint64_t>() % 64;
        r.virtual_time = in.ConsumeFloatingPoint<double>();
        r.measured_utilisation =
            in.ConsumeBool() ? in.ConsumeProbability<double>() : in.ConsumeFloatingPoint<double>();
        r.periods = periods(in);
        r.wall_ns = in.ConsumeIntegral<std::int64_t>();
        if (!fbsched::transport::detail::validate(TypeId::utilisation_report, &r).ok()) break;
        if (const auto rep = fbsched::wire::from_msg(r)) host.on_report(*rep, decisions);
        break;
      }
      case 1: {  // the truth that goes with a report (ideal)
        msg::TrueExecutionTimes t;
        t.executor_id = in.ConsumeIntegralInRange<std::uint32_t>(0, 3);
        t.seq = in.ConsumeIntegral<std::uint64_t>() % 64;
        t.virtual_time = in.ConsumeFloatingPoint<double>();
        t.execution_times = periods(in);
        t.others_utilisation = in.ConsumeFloatingPoint<double>();
        if (!fbsched::transport::detail::validate(TypeId::true_execution_times, &t).ok()) break;
        if (const auto tr = fbsched::wire::from_msg(t)) host.on_truth(*tr, decisions);
        break;
      }
      case 2: {  // a command from anyone
        msg::PeriodCommand c;
        c.executor_id = 0;
        c.seq = in.ConsumeIntegral<std::uint64_t>() % 64;
        c.periods = periods(in);
        c.eta = in.ConsumeFloatingPoint<double>();
        c.policy = in.ConsumeRandomLengthString(40);
        offer(c);
        break;
      }
      default:  // the executor's next invocation
        ++report_seq;
        break;
    }
    // Every decision the scheduler makes goes out, and the executor judges it.
    for (const auto& d : decisions) offer(fbsched::wire::to_msg(d, spec.name, 0, "scheduler"));
    decisions.clear();
    (void)accept.resolve(answer);
  }
  return 0;
}
