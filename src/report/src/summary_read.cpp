#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "fbsched/report/table.hpp"

namespace fbsched::report {
namespace {
// JSON null (a NaN when written) reads back as NaN.
double num(const YAML::Node& n) {
  return n.IsNull() ? std::numeric_limits<double>::quiet_NaN() : n.as<double>();
}
std::vector<double> nums(const YAML::Node& n) {
  std::vector<double> v;
  for (const auto& x : n) v.push_back(num(x));
  return v;
}
}  // namespace

sim::Summary read_summary(const std::filesystem::path& file) {
  try {
    const YAML::Node j = YAML::LoadFile(file.string());  // JSON is YAML
    sim::Summary s;
    s.scenario = j["scenario"].as<std::string>();
    s.policy = j["policy"].as<std::string>();
    s.noise = num(j["noise"]);
    s.seed = j["seed"].as<std::uint64_t>();
    s.duration = num(j["duration"]);
    s.mean_error = num(j["error"]["mean"]);
    s.max_error = num(j["error"]["max"]);
    s.error_per_second = nums(j["error"]["per_second"]);
    s.actual_utilisation_per_second = nums(j["utilisation"]["actual_per_second"]);
    s.measured_utilisation_per_second = nums(j["utilisation"]["measured_per_second"]);
    for (const auto& t : j["tasks"]) {
      sim::Summary::Task task;
      task.name = t["name"].as<std::string>();
      task.jobs = t["jobs"].as<std::uint64_t>();
      task.completed = t["completed"].as<std::uint64_t>();
      task.deadline_misses = t["deadline_misses"].as<std::uint64_t>();
      for (const auto& m : t["misses_per_second"])
        task.misses_per_second.push_back(m.as<std::uint64_t>());
      s.tasks.push_back(std::move(task));
    }
    s.invocations = j["scheduler"]["invocations"].as<std::uint64_t>();
    s.rejected_commands = j["scheduler"]["rejected_commands"].as<std::uint64_t>();
    s.unanswered_reports = j["scheduler"]["unanswered_reports"].as<std::uint64_t>();
    if (j["scheduler"]["foreign_commands"])
      s.foreign_commands = j["scheduler"]["foreign_commands"].as<std::uint64_t>();
    return s;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file.string() + ": not a valid fbsched summary: " + e.what());
  }
}

}  // namespace fbsched::report
