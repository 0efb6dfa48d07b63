// SPDX-License-Identifier: Apache-2.0
#include "fbsched/report/outputs.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace fbsched::report {

namespace {

// Fixed formatting keeps outputs byte-identical across runs and processes.
std::string num(double v) {
  if (std::isnan(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string json_num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

template <typename T, typename F>
std::string json_list(const std::vector<T>& v, F f) {
  std::string o = "[";
  for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + f(v[i]);
  return o + "]";
}

class Csv {
 public:
  explicit Csv(const std::filesystem::path& p) : out_(p) {
    if (!out_) throw std::runtime_error(p.string() + ": cannot write");
  }
  Csv& operator<<(const std::string& s) {
    out_ << s;
    return *this;
  }

 private:
  std::ofstream out_;
};

}  // namespace

std::string summary_json(const sim::Summary& s) {
  const auto nums = [](const std::vector<double>& v) { return json_list(v, json_num); };
  const auto ints = [](const std::vector<std::uint64_t>& v) {
    return json_list(v, [](std::uint64_t x) { return std::to_string(x); });
  };
  std::string o = "{\n";
  o += "  \"scenario\": " + json_str(s.scenario) + ",\n";
  o += "  \"policy\": " + json_str(s.policy) + ",\n";
  o += "  \"noise\": " + json_num(s.noise) + ",\n";
  o += "  \"seed\": " + std::to_string(s.seed) + ",\n";
  o += "  \"duration\": " + json_num(s.duration) + ",\n";
  o += "  \"error\": {\"mean\": " + json_num(s.mean_error) + ", \"max\": " + json_num(s.max_error) +
       ", \"per_second\": " + nums(s.error_per_second) + "},\n";
  o += "  \"utilisation\": {\"actual_per_second\": " + nums(s.actual_utilisation_per_second) +
       ", \"measured_per_second\": " + nums(s.measured_utilisation_per_second) + "},\n";
  o += "  \"tasks\": [";
  for (std::size_t i = 0; i < s.tasks.size(); ++i) {
    const auto& t = s.tasks[i];
    o += std::string(i ? ",\n" : "\n") + "    {\"name\": " + json_str(t.name) +
         ", \"jobs\": " + std::to_string(t.jobs) +
         ", \"completed\": " + std::to_string(t.completed) +
         ", \"deadline_misses\": " + std::to_string(t.deadline_misses) +
         ", \"misses_per_second\": " + ints(t.misses_per_second) + "}";
  }
  o += "\n  ],\n";
  o += "  \"scheduler\": {\"invocations\": " + std::to_string(s.invocations) +
       ", \"rejected_commands\": " + std::to_string(s.rejected_commands) +
       ", \"unanswered_reports\": " + std::to_string(s.unanswered_reports) +
       ", \"foreign_commands\": " + std::to_string(s.foreign_commands) + "}\n}\n";
  return o;
}

void write_outputs(const sim::RunResult& r, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  {
    Csv c(dir / "trajectory.csv");
    std::string h = "t";
    for (const auto& l : r.loop_names) h += ",pos_" + l;
    for (const auto& l : r.loop_names) h += ",ref_" + l;
    c << h + ",err\n";
    for (std::size_t k = 0; k < r.grid_t.size(); ++k) {
      std::string row = num(kernel::to_seconds(r.grid_t[k]));
      for (const auto& p : r.position) row += "," + num(p[k]);
      for (const auto& p : r.reference) row += "," + num(p[k]);
      c << row + "," + num(r.error[k]) + "\n";
    }
  }
  {
    Csv c(dir / "scheduler.csv");
    std::string h = "seq,t,u_measured,u_actual,outcome";
    for (const auto& n : r.control_names) h += ",h_" + n;
    c << h + "\n";
    for (const auto& inv : r.invocations) {
      std::string row = std::to_string(inv.seq) + "," + num(kernel::to_seconds(inv.t)) + "," +
                        num(inv.measured_utilisation) + "," + num(inv.actual_utilisation) + "," +
                        sim::to_string(inv.outcome);
      for (double p : inv.periods) row += "," + num(p);
      c << row + "\n";
    }
  }
  {
    Csv c(dir / "periods.csv");
    std::string h = "t";
    for (const auto& n : r.control_names) h += ",h_" + n;
    c << h + "\n";
    for (const auto& p : r.periods) {
      std::string row = num(kernel::to_seconds(p.t));
      for (double v : p.periods) row += "," + num(v);
      c << row + "\n";
    }
  }
  {
    Csv c(dir / "utilisation.csv");
    c << "t0,t1,u_actual\n";
    for (const auto& w : r.windows)
      c << num(kernel::to_seconds(w.t0)) + "," + num(kernel::to_seconds(w.t1)) + "," +
               num(w.busy_fraction) + "\n";
  }
  {
    Csv c(dir / "jobs.csv");
    c << "t,task,job,event\n";
    for (const auto& e : r.jobs)
      c << num(kernel::to_seconds(e.t)) + "," + r.task_names.at(e.task) + "," +
               std::to_string(e.job) + "," + kernel::to_string(e.kind) + "\n";
  }
  std::ofstream(dir / "summary.json") << summary_json(r.summary);
}

}  // namespace fbsched::report
