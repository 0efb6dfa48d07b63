// SPDX-License-Identifier: Apache-2.0
#include <utility>

#include "fbsched/sim/acceptance.hpp"
#include "fbsched/sim/ports.hpp"

namespace fbsched::sim {

LocalScheduler::LocalScheduler(const sched::PolicyRegistry& registry, sched::PolicySpec spec)
    : host_(registry, std::move(spec)) {}

Answer LocalScheduler::decide(const Report& report, CommandAcceptance& accept) {
  out_.clear();
  // Virtual time orders the reports: one process, one run, no restarts.
  host_.on_report({0, report.seq, kernel::to_seconds(report.t), report.measured_utilisation,
                   report.periods, report.t, report.exec_times, report.load_utilisation},
                  out_);
  if (host_.needs_truth())
    host_.on_truth({0, report.seq, report.truth.control_exec, report.truth.others_utilisation},
                   out_);
  Answer a;
  if (out_.empty()) return a;
  Command c{out_.back().seq, std::move(out_.back().periods), kLocalScheduler};
  if (accept.offer(c, report.seq))
    a.rejected = true;
  else
    a.command = std::move(c);
  return a;
}

}  // namespace fbsched::sim
