// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fbsched/config/yaml.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/report/table.hpp"

namespace fbsched::report {
namespace {

using config::Node;

// JSON null (a NaN when written) reads back as NaN.
double num(const Node& n) {
  return n.require().is_null() ? std::numeric_limits<double>::quiet_NaN() : n.number();
}
std::vector<double> nums(const Node& n) {
  std::vector<double> v;
  for (const Node& x : n.require().items()) v.push_back(num(x));
  return v;
}
std::uint64_t count(const Node& n) {
  return static_cast<std::uint64_t>(n.require().integer(0));
}

}  // namespace

sim::Summary read_summary(const std::filesystem::path& file) {
  try {
    const Node j = config::load_yaml(file, "summary file");  // JSON is YAML
    // Version 1 (before 0.2) had no schema_version and the same results.
    if (const Node v = j["schema_version"]) (void)v.integer(1, kSummarySchemaVersion);
    sim::Summary s;
    s.scenario = j["scenario"].require().text();
    s.policy = j["policy"].require().text();
    s.noise = num(j["noise"]);
    s.seed = count(j["seed"]);
    s.duration = num(j["duration"]);
    s.mean_error = num(j["error"]["mean"]);
    s.max_error = num(j["error"]["max"]);
    s.error_per_second = nums(j["error"]["per_second"]);
    s.actual_utilisation_per_second = nums(j["utilisation"]["actual_per_second"]);
    s.measured_utilisation_per_second = nums(j["utilisation"]["measured_per_second"]);
    for (const Node& t : j["tasks"].require().items()) {
      sim::Summary::Task task;
      task.name = t["name"].require().text();
      task.jobs = count(t["jobs"]);
      task.completed = count(t["completed"]);
      task.deadline_misses = count(t["deadline_misses"]);
      for (const Node& m : t["misses_per_second"].require().items())
        task.misses_per_second.push_back(count(m));
      s.tasks.push_back(std::move(task));
    }
    const Node sched = j["scheduler"];
    s.invocations = count(sched["invocations"]);
    s.rejected_commands = count(sched["rejected_commands"]);
    s.unanswered_reports = count(sched["unanswered_reports"]);
    if (const Node f = sched["foreign_commands"]) s.foreign_commands = count(f);
    if (const Node f = sched["fallback_invocations"]) {
      s.fallback_invocations = count(f);
      s.fallback_first = num(sched["fallback_first"]);
      s.fallback_last = num(sched["fallback_last"]);
    }
    if (const Node v = j["verdict"]) {
      const std::string kind = v["kind"].require().text();
      s.verdict.kind = kind == "diverged"   ? sim::Verdict::Kind::diverged
                       : kind == "degraded" ? sim::Verdict::Kind::degraded
                                            : sim::Verdict::Kind::valid;
      s.verdict.at = num(v["at"]);
      s.verdict.reason = v["reason"].require().text();
      s.reached = num(v["reached"]);
    }
    return s;
  } catch (const config::ConfigError& e) {
    throw std::runtime_error(file.string() + ": not a valid fbsched summary: " + e.what());
  }
}

}  // namespace fbsched::report
