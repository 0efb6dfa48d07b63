// SPDX-License-Identifier: Apache-2.0
// fbsched-fuzzy-search: a grid search over the output membership functions of
// the paper design, counting the Table 2 matches with fbsched's own generator
// (Design::from_fll, generate_table, compare). See docs/fuzzy.md §2.
//
// The output terms are triangles symmetric about 0: ZE = (-w0, 0, w0),
// PS = (p1 - w1, p1, p1 + w1), PM = (p2 - w2, p2, p2 + w2),
// PB = (p3 - w3, p3, p3 + w3), and NS, NM, NB their mirror images. Inputs,
// rules, inference and defuzzifier are those of data/fuzzy/paper.fll.
//
//   stage 1 "common": p1, p2, p3 and one half-width w = w0 = ... = w3
//   stage 2 "widths": p1, p2, p3 and w0, w1, w2, w3 independently
//
// Every value lies on a grid of step 1/6, which contains the evenly spaced
// design (peaks 7/3, 14/3, 7, width 7/3). The ranking is: most matches, then
// smallest largest difference, then the smallest distance from the evenly
// spaced design (sum of |parameter - even value|), then the largest margin
// (the smallest distance of a matching cell's raw centroid from a rounding
// boundary).

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "fbsched/component/cli.hpp"
#include "fbsched/fuzzy/design.hpp"
#include "fbsched/fuzzy/table_gen.hpp"
#include "fbsched/sched/fuzzy_table.hpp"

namespace {

using fbsched::fuzzy::Comparison;
using fbsched::fuzzy::Design;
using fbsched::fuzzy::GeneratedTable;
using fbsched::sched::LookupTable;

// Parameters in units of 1/6.
struct Params {
  int p1 = 14, p2 = 28, p3 = 42;
  int w0 = 14, w1 = 14, w2 = 14, w3 = 14;
};
constexpr Params kEven{};

double u(int sixths) {
  return sixths / 6.0;
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return buf;
}

std::string tri(const char* name, double a, double b, double c) {
  return std::string("  term: ") + name + " Triangle " + num(a) + " " + num(b) + " " + num(c) +
         "\n";
}

const char* const kInputs =
    "  term: NB Triangle -9 -6 -3\n"
    "  term: NS Triangle -6 -3 0\n"
    "  term: ZE Triangle -3 0 3\n"
    "  term: PS Triangle 0 3 6\n"
    "  term: PB Triangle 3 6 9\n";

const char* const kRules[5][5] = {{"PB", "PB", "PB", "PB", "PM"},
                                  {"PB", "PB", "PM", "PS", "ZE"},
                                  {"PM", "PS", "ZE", "ZE", "NS"},
                                  {"PS", "ZE", "ZE", "NS", "NM"},
                                  {"ZE", "NS", "NM", "NB", "NB"}};

std::string describe(const Params& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "peaks 0, +-%s, +-%s, +-%s; half-widths %s, %s, %s, %s",
                num(u(p.p1)).c_str(), num(u(p.p2)).c_str(), num(u(p.p3)).c_str(),
                num(u(p.w0)).c_str(), num(u(p.w1)).c_str(), num(u(p.w2)).c_str(),
                num(u(p.w3)).c_str());
  return buf;
}

std::string fll(const Params& p) {
  std::string s = "Engine: FuzzyFeedbackScheduler\n";
  for (const char* v : {"E", "EC"})
    s += std::string("InputVariable: ") + v +
         "\n  enabled: true\n  range: -6.000 6.000\n  lock-range: true\n" + kInputs;
  s += "OutputVariable: RF\n  enabled: true\n  range: -7.000 7.000\n  lock-range: false\n"
       "  aggregation: Maximum\n  defuzzifier: Centroid 1000\n  default: nan\n"
       "  lock-previous: false\n";
  const double p1 = u(p.p1), p2 = u(p.p2), p3 = u(p.p3);
  const double w0 = u(p.w0), w1 = u(p.w1), w2 = u(p.w2), w3 = u(p.w3);
  s += tri("NB", -p3 - w3, -p3, -p3 + w3);
  s += tri("NM", -p2 - w2, -p2, -p2 + w2);
  s += tri("NS", -p1 - w1, -p1, -p1 + w1);
  s += tri("ZE", -w0, 0, w0);
  s += tri("PS", p1 - w1, p1, p1 + w1);
  s += tri("PM", p2 - w2, p2, p2 + w2);
  s += tri("PB", p3 - w3, p3, p3 + w3);
  s += "RuleBlock: table1\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n"
       "  implication: Minimum\n  activation: General\n";
  const char* const in[5] = {"NB", "NS", "ZE", "PS", "PB"};
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      s += std::string("  rule: if E is ") + in[i] + " and EC is " + in[j] + " then RF is " +
           kRules[i][j] + "\n";
  return s;
}

struct Result {
  Params p;
  int matches = 0;
  int max_diff = 0;
  int distance = 0;     // in sixths, from the even design
  double margin = 0.0;  // smallest distance of a matching raw centroid from a boundary
};

bool better(const Result& a, const Result& b) {
  if (a.matches != b.matches) return a.matches > b.matches;
  if (a.max_diff != b.max_diff) return a.max_diff < b.max_diff;
  if (a.distance != b.distance) return a.distance < b.distance;
  return a.margin > b.margin;
}

Result evaluate(const Params& p, const LookupTable& reference) {
  Design d = Design::from_fll(fll(p), "search");
  const GeneratedTable g = generate_table(d);
  const Comparison c = compare(g, reference);
  Result r{p, c.matches, c.max_abs_diff, 0, 1.0};
  r.distance = std::abs(p.p1 - kEven.p1) + std::abs(p.p2 - kEven.p2) + std::abs(p.p3 - kEven.p3) +
               std::abs(p.w0 - kEven.w0) + std::abs(p.w1 - kEven.w1) + std::abs(p.w2 - kEven.w2) +
               std::abs(p.w3 - kEven.w3);
  for (int qe = -6; qe <= 6; ++qe)
    for (int qec = -6; qec <= 6; ++qec)
      if (g.table.at(qe, qec) == reference.at(qe, qec)) {
        const double x = g.raw_at(qe, qec);
        const double off = std::abs(x - (std::floor(x) + 0.5));
        // An exact tie is settled by the rounding rule, not by the design.
        if (off >= fbsched::fuzzy::kTieTolerance) r.margin = std::min(r.margin, off);
      }
  return r;
}

struct Range {
  int lo, hi;  // inclusive, in sixths
};

std::vector<Params> grid(const std::string& stage) {
  // Ranges in sixths: p1 in [1.5, 3.5], p2 in [3.5, 5.5], p3 in [5.5, 7.5],
  // half-widths in [1.5, 3.5] (stage 1) or [1.5, 3.5] each (stage 2, step 1/3).
  std::vector<Params> out;
  const Range p1{9, 21}, p2{21, 33}, p3{33, 45}, w{9, 21};
  if (stage == "common") {
    for (int a = p1.lo; a <= p1.hi; ++a)
      for (int b = p2.lo; b <= p2.hi; ++b)
        for (int c = p3.lo; c <= p3.hi; ++c)
          for (int x = w.lo; x <= w.hi; ++x) out.push_back({a, b, c, x, x, x, x});
  } else if (stage == "even") {
    out.push_back(kEven);
  } else if (stage == "width") {
    // The even peaks with one common half-width.
    for (int x = w.lo; x <= w.hi; ++x) out.push_back({14, 28, 42, x, x, x, x});
  } else if (stage == "widths") {
    // Each peak at its even value or 1/3 either side, each half-width
    // independently in [13/6, 19/6]: 3^3 * 7^4 = 64827 designs.
    for (int a = 12; a <= 16; a += 2)
      for (int b = 26; b <= 30; b += 2)
        for (int c = 40; c <= 44; c += 2)
          for (int x0 = 13; x0 <= 19; ++x0)
            for (int x1 = 13; x1 <= 19; ++x1)
              for (int x2 = 13; x2 <= 19; ++x2)
                for (int x3 = 13; x3 <= 19; ++x3) out.push_back({a, b, c, x0, x1, x2, x3});
  } else {
    std::cerr << "unknown stage '" << stage << "' (common, widths)\n";
    std::exit(2);
  }
  return out;
}

}  // namespace

int search(const fbsched::component::Cli& cli) {
  const std::string stage = cli.get("--stage").value_or("common");
  if (stage != "common" && stage != "widths")
    throw fbsched::component::UsageError("--stage: unknown stage '" + stage + "' (common, widths)");
  const auto jobs = static_cast<unsigned>(cli.uint("--jobs", 256).value_or(1));
  if (jobs == 0) throw fbsched::component::UsageError("--jobs: must be at least 1");
  const auto top = static_cast<int>(cli.uint("--top", 100000).value_or(20));
  const std::string write_best = cli.get("--write-best").value_or("");
  const LookupTable reference = LookupTable::paper();
  const std::vector<Params> cands = grid(stage);
  std::vector<Result> results(cands.size());
  const auto start = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < jobs; ++t)
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < cands.size(); i = next++)
        results[i] = evaluate(cands[i], reference);
    });
  for (auto& t : pool) t.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::map<int, int, std::greater<>> histogram;
  for (const auto& r : results) ++histogram[r.matches];
  std::stable_sort(results.begin(), results.end(), better);
  std::printf("stage %s: %zu designs in %.1f s (%u threads)\n", stage.c_str(), cands.size(),
              seconds, jobs);
  std::printf("matches: designs");
  int shown = 0;
  for (const auto& [m, n] : histogram) {
    if (shown++ == 6) break;
    std::printf("  %d: %d", m, n);
  }
  std::printf("\n");
  for (int i = 0; i < top && i < static_cast<int>(results.size()); ++i) {
    const Result& r = results[static_cast<std::size_t>(i)];
    std::printf("%3d/169 max %d dist %5.3f margin %.4f  %s\n", r.matches, r.max_diff,
                r.distance / 6.0, r.margin, describe(r.p).c_str());
  }
  if (!write_best.empty()) {
    std::ofstream f(write_best);
    f << fll(results.front().p);
    if (!f.flush()) throw std::runtime_error(write_best + ": cannot write");
    std::printf("wrote %s\n", write_best.c_str());
  }
  return 0;
}

int main(int argc, char** argv) {
  fbsched::component::Cli cli("fbsched-fuzzy-search",
                              "Grid search over the output membership functions of the paper "
                              "design, counting the Table 2 matches (docs/fuzzy.md section 2).");
  cli.option("--stage", "common|widths",
             "common: peaks and one half-width (default); widths: every half-width free")
      .option("--jobs", "N", "threads (default 1)")
      .option("--top", "K", "print the K best designs (default 20)")
      .option("--write-best", "FILE.fll", "write the best design as a fuzzylite file");
  return fbsched::component::run(cli, argc, argv, [&] { return search(cli); });
}
