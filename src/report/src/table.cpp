// SPDX-License-Identifier: Apache-2.0
#include "fbsched/report/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "fbsched/report/csv.hpp"

namespace fbsched::report {
namespace {

// A non-finite number is never printed as one: "n/a", in the same width.
std::string fmt(const char* f, double v) {
  char buf[64];
  if (!std::isfinite(v)) {
    std::string spec(f);  // "%-9.3f" -> "%-9s"
    const auto end = spec.find_first_of(".gfe", 1);
    spec = spec.substr(0, end) + "s";
    std::snprintf(buf, sizeof buf, spec.c_str(), "n/a");
    return buf;
  }
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A number left-aligned in a column of `width` characters, the last one kept
// blank: fixed point with `precision` decimals while it fits, else in
// exponent form with as many digits as fit, so that a huge value (a run far
// off its track) never runs into the next column.
std::string cell(double v, int width, int precision) {
  char f[32];
  std::snprintf(f, sizeof f, "%%-%d.%df", width, precision);
  std::string s = fmt(f, v);
  const auto fits = [width](const std::string& t) {
    return static_cast<int>(t.size()) == width && t.back() == ' ';
  };
  for (int p = std::max(0, width - 7); !fits(s) && p >= 0; --p) {
    std::snprintf(f, sizeof f, "%%-%d.%de", width, p);
    s = fmt(f, v);
  }
  return s;
}

struct Stat {
  double mean = 0.0, sd = 0.0;
};
template <typename F>
Stat stat(const std::vector<sim::Summary>& runs, F f) {
  Stat s;
  if (runs.empty()) return s;
  for (const auto& r : runs) s.mean += f(r);
  s.mean /= static_cast<double>(runs.size());
  if (runs.size() > 1) {
    for (const auto& r : runs) s.sd += (f(r) - s.mean) * (f(r) - s.mean);
    s.sd = std::sqrt(s.sd / static_cast<double>(runs.size() - 1));
  }
  return s;
}

}  // namespace

void print_run(std::ostream& os, const sim::Summary& s) {
  os << "results: scenario " << s.scenario << ", policy " << s.policy
     << ", r = " << fmt("%g", s.noise) << ", seed " << s.seed << "\n";
  if (!s.verdict.valid())
    os << "  NOT VALID (" << sim::to_string(s.verdict.kind) << "): " << s.verdict.reason << "\n";
  if (std::isfinite(s.mean_error))
    os << "  mean tracking error   " << fmt("%.4f", s.mean_error * 1e3) << " mm   (max "
       << fmt("%.3f", s.max_error * 1e3) << " mm)\n";
  else
    os << "  mean tracking error   diverged (the tracking error is not finite)\n";
  os << "  error per second      ";
  for (std::size_t i = 0; i < s.error_per_second.size(); ++i)
    os << i << "-" << i + 1 << "s: " << fmt("%.4f", s.error_per_second[i] * 1e3) << "  ";
  os << "[mm]\n  actual U per second   ";
  for (double u : s.actual_utilisation_per_second) os << fmt("%.3f", u) << "  ";
  os << "\n  measured U per second ";
  for (double u : s.measured_utilisation_per_second) os << fmt("%.3f", u) << "  ";
  os << "\n  deadline misses       ";
  for (const auto& t : s.tasks) os << t.name << " " << t.deadline_misses << "/" << t.jobs << "  ";
  os << "\n  FS invocations        " << s.invocations << " (rejected commands "
     << s.rejected_commands << ", unanswered " << s.unanswered_reports << ", for other executors "
     << s.foreign_commands << ")\n";
  if (s.fallback_invocations > 0)
    os << "  fallback              " << s.fallback_invocations
       << " invocations, t = " << fmt("%.3f", s.fallback_first) << " .. "
       << fmt("%.3f", s.fallback_last) << " s\n";
}

void print_sweep(std::ostream& os, const std::string& scenario, int seeds,
                 const std::vector<SweepRow>& rows) {
  os << "fbsched sweep: scenario " << scenario << ", " << seeds
     << " seeds per cell (mean ± sd over seeds)\n\n";
  std::size_t seconds = 0, ntasks = 0;
  for (const auto& r : rows)
    if (!r.runs.empty()) {
      seconds = r.runs[0].error_per_second.size();
      ntasks = r.runs[0].tasks.size();
    }
  char line[512];
  os << "policy      r     mean err [mm]      error per second [mm]";
  os << std::string(seconds * 9 > 21 ? seconds * 9 - 21 : 0, ' ') << "  deadline misses";
  os << std::string(ntasks * 8 > 15 ? ntasks * 8 - 15 : 0, ' ') << "  actual U per second\n";
  os << "                                       ";
  for (std::size_t i = 0; i < seconds; ++i) {
    std::snprintf(line, sizeof line, "%-9s",
                  (std::to_string(i) + "-" + std::to_string(i + 1) + "s").c_str());
    os << line;
  }
  os << "  ";
  if (!rows.empty() && !rows[0].runs.empty())
    for (const auto& t : rows[0].runs[0].tasks) {
      std::snprintf(line, sizeof line, "%-8s", t.name.c_str());
      os << line;
    }
  os << "  ";
  for (std::size_t i = 0; i < seconds; ++i) {
    std::snprintf(line, sizeof line, "%-7s",
                  (std::to_string(i) + "-" + std::to_string(i + 1)).c_str());
    os << line;
  }
  os << "\n";
  for (const auto& r : rows) {
    // A diverged run stopped early: its mean is no figure (sim::sweep_stats).
    const Stat e = stat(r.runs, [](const sim::Summary& s) {
      return s.verdict.kind == sim::Verdict::Kind::diverged
                 ? std::numeric_limits<double>::infinity()
                 : s.mean_error * 1e3;
    });
    const std::string r_text =
        r.policy == "open" || r.policy == "ideal" ? "-" : fmt("%.2f", r.noise);
    if (std::isfinite(e.mean) && std::isfinite(e.sd)) {
      const std::string mean = cell(e.mean, 9, 4), sd = cell(e.sd, 9, 4);
      // The mean right-aligned in 8 characters, as "%8.4f" would.
      std::snprintf(line, sizeof line, "%-10s  %-4s  %8s ± %s ", r.policy.c_str(), r_text.c_str(),
                    mean.substr(0, mean.find(' ')).c_str(), sd.c_str());
    } else  // one diverged seed makes the cell's mean meaningless
      std::snprintf(line, sizeof line, "%-10s  %-4s  %-19s  ", r.policy.c_str(), r_text.c_str(),
                    "diverged");
    os << line;
    for (std::size_t i = 0; i < seconds; ++i) {
      const Stat es =
          stat(r.runs, [i](const sim::Summary& s) { return s.error_per_second[i] * 1e3; });
      os << cell(es.mean, 9, 3);
    }
    os << "  ";
    for (std::size_t t = 0; t < ntasks; ++t) {
      const Stat m = stat(r.runs, [t](const sim::Summary& s) {
        return static_cast<double>(s.tasks[t].deadline_misses);
      });
      os << cell(m.mean, 8, 1);
    }
    os << "  ";
    for (std::size_t i = 0; i < seconds; ++i) {
      const Stat u =
          stat(r.runs, [i](const sim::Summary& s) { return s.actual_utilisation_per_second[i]; });
      os << cell(u.mean, 7, 3);
    }
    os << "\n";
  }
}

void write_sweep_csv(const std::filesystem::path& file, const std::vector<SweepRow>& rows) {
  if (file.has_parent_path()) create_output_dir(file.parent_path());
  CsvWriter c(file);
  c.text("policy").text("noise").text("seed").text("diverged").text("mean_error").text("max_error");
  const auto* first = rows.empty() || rows[0].runs.empty() ? nullptr : &rows[0].runs[0];
  if (first) {
    for (std::size_t i = 0; i < first->error_per_second.size(); ++i)
      c.text("error_s" + std::to_string(i));
    for (std::size_t i = 0; i < first->actual_utilisation_per_second.size(); ++i)
      c.text("u_actual_s" + std::to_string(i));
    for (const auto& t : first->tasks) c.text("misses_" + t.name);
  }
  c.end();
  for (const auto& r : rows)
    for (const auto& s : r.runs) {
      c.text(r.policy).number(r.noise).integer(s.seed);
      const bool diverged =
          s.verdict.kind == sim::Verdict::Kind::diverged || !std::isfinite(s.mean_error);
      c.integer(std::uint64_t{diverged ? 1u : 0u});
      c.number(s.mean_error).number(s.max_error);
      for (const double v : s.error_per_second) c.number(v);
      for (const double v : s.actual_utilisation_per_second) c.number(v);
      for (const auto& t : s.tasks) c.integer(t.deadline_misses);
      c.end();
    }
  c.close();
}

void write_stats_csv(const std::filesystem::path& file, const std::vector<sim::CellStats>& cells,
                     std::optional<double> threshold) {
  if (file.has_parent_path()) create_output_dir(file.parent_path());
  CsvWriter c(file);
  for (const char* h : {"policy", "noise", "runs", "error_mean", "error_sd", "error_median",
                        "error_p95", "error_p99", "error_max", "runs_above", "threshold"})
    c.text(h);
  const std::vector<std::string> no_tasks;
  const auto& names = cells.empty() ? no_tasks : cells.front().task_names;
  for (const auto& t : names) c.text("misses_mean_" + t);
  for (const auto& t : names) c.text("misses_max_" + t);
  c.text("u_error").text("u_worst_after_1s").text("u_worst_mean_after_1s").text("runs_diverged");
  c.text("runs_degraded");
  c.end();
  for (const auto& cell : cells) {
    if (cell.task_names != names)
      throw std::logic_error("write_stats_csv: cells have different tasks");
    const auto& e = cell.error;
    c.text(cell.policy).number(cell.noise).integer(std::uint64_t{e.n});
    c.number(e.mean).number(e.sd).number(e.median).number(e.p95).number(e.p99).number(e.max);
    c.integer(std::uint64_t{e.above}).number(threshold);
    for (const double m : cell.misses_mean) c.number(m);
    for (const double m : cell.misses_max) c.number(m);
    c.number(cell.u_error).number(cell.u_worst_after_1s).number(cell.u_worst_mean_after_1s);
    c.integer(std::uint64_t{cell.diverged}).integer(std::uint64_t{cell.degraded}).end();
  }
  c.close();
}

}  // namespace fbsched::report
