// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sim/sweep_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace fbsched::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Ascending, NaN above everything (a strict weak order, unlike operator<).
bool before(double a, double b) {
  if (std::isnan(a)) return false;
  if (std::isnan(b)) return true;
  return a < b;
}

// Quantile of sorted values.
double sorted_quantile(const std::vector<double>& x, double q) {
  if (x.empty()) return kNaN;
  const double h = q * static_cast<double>(x.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const double frac = h - static_cast<double>(lo);
  if (lo + 1 >= x.size() || frac == 0.0) return x[lo];
  const double a = x[lo], b = x[lo + 1];
  if (std::isnan(a) || std::isnan(b)) return kNaN;
  if (!std::isfinite(a) || !std::isfinite(b)) return a == b ? a : (std::isinf(b) ? b : a);
  return a + frac * (b - a);
}

// A number for a table, never a non-finite one: "-" for NaN (no value), and
// "diverged" for an infinite error (a run whose plant blew up).
std::string fmt(const char* f, double v) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return "diverged";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

double quantile(std::vector<double> values, double q) {
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("quantile: q must be in [0, 1]");
  std::sort(values.begin(), values.end(), before);
  return sorted_quantile(values, q);
}

Tail tail(const std::vector<double>& values, std::optional<double> threshold) {
  Tail t;
  t.n = values.size();
  if (values.empty()) {
    t.mean = t.sd = t.median = t.p95 = t.p99 = t.max = kNaN;
    return t;
  }
  std::vector<double> x = values;
  std::sort(x.begin(), x.end(), before);
  double sum = 0.0;
  for (double v : values) sum += v;
  t.mean = sum / static_cast<double>(t.n);
  if (t.n > 1) {
    double ss = 0.0;
    for (double v : values) ss += (v - t.mean) * (v - t.mean);
    t.sd = std::sqrt(ss / static_cast<double>(t.n - 1));
  } else {
    t.sd = kNaN;
  }
  t.median = sorted_quantile(x, 0.5);
  t.p95 = sorted_quantile(x, 0.95);
  t.p99 = sorted_quantile(x, 0.99);
  t.max = x.back();
  if (threshold)
    t.above = static_cast<std::size_t>(std::count_if(
        values.begin(), values.end(), [&](double v) { return std::isnan(v) || v > *threshold; }));
  return t;
}

std::vector<CellStats> sweep_stats(const std::vector<SweepRow>& rows, double u_ref,
                                   std::optional<double> threshold) {
  std::vector<CellStats> cells;
  cells.reserve(rows.size());
  for (const auto& row : rows) {
    CellStats c;
    c.policy = row.policy;
    c.noise = row.noise;
    std::vector<double> errors;
    errors.reserve(row.runs.size());
    for (const auto& run : row.runs) {
      // A run that diverged stopped at the bound: its mean covers only the
      // time it reached, so it is no figure to average; it counts as infinite.
      const bool diverged =
          run.verdict.kind == Verdict::Kind::diverged || !std::isfinite(run.mean_error);
      if (diverged) ++c.diverged;
      if (run.verdict.kind == Verdict::Kind::degraded) ++c.degraded;
      errors.push_back(diverged ? std::numeric_limits<double>::infinity() : run.mean_error);
    }
    c.error = tail(errors, threshold);
    if (!row.runs.empty())
      for (const auto& t : row.runs.front().tasks) c.task_names.push_back(t.name);
    const std::size_t ntasks = c.task_names.size();
    c.misses_mean.assign(ntasks, 0.0);
    c.misses_max.assign(ntasks, 0.0);
    // Utilisation over the seconds each run reached (a diverged run stopped early).
    std::vector<double> u_mean_per_second;
    std::vector<std::size_t> u_runs_per_second;
    std::size_t u_runs = 0;
    for (const auto& run : row.runs) {
      if (run.tasks.size() != ntasks)
        throw std::logic_error("sweep_stats: runs of one cell have different tasks");
      for (std::size_t k = 0; k < ntasks; ++k) {
        const auto m = static_cast<double>(run.tasks[k].deadline_misses);
        c.misses_mean[k] += m;
        c.misses_max[k] = std::max(c.misses_max[k], m);
      }
      const auto& u = run.actual_utilisation_per_second;
      double dev = 0.0;
      std::size_t reached = 0;
      for (std::size_t s = 0; s < u.size(); ++s) {
        if (!std::isfinite(u[s])) continue;  // a second the run did not reach
        dev += std::fabs(u[s] - u_ref);
        ++reached;
        if (s >= 1) c.u_worst_after_1s = std::max(c.u_worst_after_1s, std::fabs(u[s] - u_ref));
        if (u_mean_per_second.size() <= s) {
          u_mean_per_second.resize(s + 1, 0.0);
          u_runs_per_second.resize(s + 1, 0);
        }
        u_mean_per_second[s] += u[s];
        ++u_runs_per_second[s];
      }
      if (reached > 0) {
        c.u_error += dev / static_cast<double>(reached);
        ++u_runs;
      }
    }
    const auto n = static_cast<double>(row.runs.size());
    if (row.runs.empty()) {
      c.u_error = c.u_worst_after_1s = c.u_worst_mean_after_1s = kNaN;
      for (std::size_t k = 0; k < ntasks; ++k) c.misses_mean[k] = kNaN;
    } else {
      for (std::size_t k = 0; k < ntasks; ++k) c.misses_mean[k] /= n;
      c.u_error = u_runs > 0 ? c.u_error / static_cast<double>(u_runs) : kNaN;
      for (std::size_t s = 1; s < u_mean_per_second.size(); ++s)
        if (u_runs_per_second[s] > 0)
          c.u_worst_mean_after_1s = std::max(
              c.u_worst_mean_after_1s,
              std::fabs(u_mean_per_second[s] / static_cast<double>(u_runs_per_second[s]) - u_ref));
    }
    cells.push_back(std::move(c));
  }
  return cells;
}

void print_tails(std::ostream& os, const std::vector<CellStats>& cells,
                 std::optional<double> threshold) {
  os << "tail of the mean tracking error over seeds [mm] (quantiles interpolated, type 7)\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-10s  %-4s  %6s  %10s  %10s  %10s  %10s  %10s  %10s  %8s",
                "policy", "r", "runs", "mean", "sd", "median", "p95", "p99", "max", "degraded");
  os << line;
  if (threshold) os << "  > " << fmt("%g", *threshold * 1e3) << " mm";
  os << "\n";
  for (const auto& c : cells) {
    const auto& e = c.error;
    std::snprintf(line, sizeof line, "%-10s  %-4s  %6zu  %10s  %10s  %10s  %10s  %10s  %10s  %8zu",
                  c.policy.c_str(),
                  c.policy == "open" || c.policy == "ideal" ? "-" : fmt("%.2f", c.noise).c_str(),
                  e.n, fmt("%.4f", e.mean * 1e3).c_str(), fmt("%.4f", e.sd * 1e3).c_str(),
                  fmt("%.4f", e.median * 1e3).c_str(), fmt("%.4f", e.p95 * 1e3).c_str(),
                  fmt("%.4f", e.p99 * 1e3).c_str(), fmt("%.4f", e.max * 1e3).c_str(), c.degraded);
    os << line;
    if (threshold) os << "  " << e.above;
    os << "\n";
  }
}

}  // namespace fbsched::sim
