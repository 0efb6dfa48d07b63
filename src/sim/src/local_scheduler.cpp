#include <utility>

#include "fbsched/sim/ports.hpp"

namespace fbsched::sim {

LocalScheduler::LocalScheduler(const sched::PolicyRegistry& registry, sched::PolicySpec spec)
    : host_(registry, std::move(spec)) {}

std::optional<Command> LocalScheduler::decide(const Report& report) {
  out_.clear();
  // Virtual time orders the reports: one process, one run, no restarts.
  host_.on_report({0, report.seq, kernel::to_seconds(report.t), report.measured_utilisation,
                   report.periods, report.t},
                  out_);
  if (host_.needs_truth())
    host_.on_truth({0, report.seq, report.truth.control_exec, report.truth.others_utilisation},
                   out_);
  if (out_.empty()) return std::nullopt;
  return Command{out_.back().seq, std::move(out_.back().periods)};
}

}  // namespace fbsched::sim
