// SPDX-License-Identifier: Apache-2.0
// fbsched: the command-line front end (simulate, sweep, fuzzy-table).
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "fbsched/component/args.hpp"
#include "fbsched/component/policies.hpp"
#include "fbsched/config/scenario.hpp"
#include "fbsched/nodes/composed.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/report/table.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/simulate.hpp"
#include "fbsched/sim/sweep.hpp"
#include "fbsched/sim/sweep_stats.hpp"
#include "fbsched/version.hpp"
#include "fuzzy_table.hpp"

namespace {

using fbsched::config::Scenario;

constexpr const char* kUsage = R"(usage:
  fbsched simulate SCENARIO [--policy NAME] [--noise R] [--seed N] [--out DIR] [--no-jobs] [--quiet]
                            [--composed]
  fbsched sweep SCENARIO [--policies a,b,...] [--noise r1,r2,...] [--seeds N] [--jobs J] [--out DIR]
                         [--threshold MM] [--stats FILE]
  fbsched fuzzy-table DESIGN [--out FILE]
  fbsched policies
)";

using fbsched::component::Args;
using fbsched::component::UsageError;

double parse_double(const std::string& opt, const std::string& s, double lo, double hi) {
  return fbsched::component::parse_number(opt, s, lo, hi);
}

std::uint64_t parse_uint(const std::string& opt, const std::string& s) {
  const Args a({opt, s}, {opt}, {});
  return *a.uint(opt);
}

std::vector<std::string> split(const std::string& s) {
  return fbsched::component::split_list(s);
}

// An unknown policy named in the scenario file is reported at its line.
void check_policy(const Scenario& sc, const fbsched::sched::PolicyRegistry& reg,
                  const char* cli_option) {
  const std::string& name = sc.scheduler.policy.name;
  if (reg.contains(name)) return;
  std::string known;
  for (const auto& n : reg.names()) known += (known.empty() ? "" : ", ") + n;
  if (cli_option != nullptr)
    throw UsageError(std::string(cli_option) + ": unknown policy '" + name + "' (known: " + known +
                     ")");
  throw fbsched::config::ConfigError(sc.source.string(), sc.scheduler.policy_line, 0,
                                     "scheduler.policy",
                                     "unknown policy '" + name + "' (known: " + known + ")");
}

int cmd_simulate(const std::vector<std::string>& argv) {
  const Args a(argv, {"--policy", "--noise", "--seed", "--out"},
               {"--no-jobs", "--quiet", "--composed"});
  if (a.positional().size() != 1) throw UsageError("simulate needs exactly one SCENARIO");
  Scenario sc = fbsched::config::load_scenario(a.positional()[0]);
  const auto reg = fbsched::component::policy_registry();
  if (auto p = a.get("--policy")) sc.scheduler.policy.name = *p;
  check_policy(sc, reg, a.has("--policy") ? "--policy" : nullptr);
  if (auto r = a.get("--noise")) sc.utilisation_noise = parse_double("--noise", *r, 0.0, 1.0);
  if (auto s = a.get("--seed")) sc.seed = parse_uint("--seed", *s);
  const std::filesystem::path out =
      a.get("--out").value_or("results/" + sc.name + "-" + sc.scheduler.policy.name);
  fbsched::sim::RunResult result;
  if (a.has("--composed")) {
    // The component nodes on one runtime over the in-process transport; their
    // logger writes the outputs.
    auto composed = fbsched::nodes::run_composed(sc, reg, {out, !a.has("--no-jobs")});
    for (const auto& n : composed.report.nodes)
      if (n.outcome != fbsched::node::NodeOutcome::completed)
        throw std::runtime_error("composed run: " + n.id + " " +
                                 std::string(fbsched::node::to_string(n.outcome)) +
                                 (n.message.empty() ? "" : ": " + n.message));
    if (!composed.result) throw std::runtime_error("composed run: the logger has no result");
    result = std::move(*composed.result);
  } else {
    result = fbsched::sim::simulate(sc, reg, {!a.has("--no-jobs")});
    fbsched::report::write_outputs(result, out);
  }
  if (!a.has("--quiet")) {
    fbsched::report::print_run(std::cout, result.summary);
    std::cout << "outputs: " << out.string() << "/\n";
  }
  return 0;
}

int cmd_sweep(const std::vector<std::string>& argv) {
  const Args a(
      argv, {"--policies", "--noise", "--seeds", "--jobs", "--out", "--threshold", "--stats"}, {});
  if (a.positional().size() != 1) throw UsageError("sweep needs exactly one SCENARIO");
  const Scenario base = fbsched::config::load_scenario(a.positional()[0]);
  const auto reg = fbsched::component::policy_registry();
  auto policies = base.sweep.policies;
  if (auto p = a.get("--policies")) policies = split(*p);
  for (const auto& p : policies)
    if (!reg.contains(p)) {
      Scenario probe = base;
      probe.scheduler.policy.name = p;
      check_policy(probe, reg, a.has("--policies") ? "--policies" : nullptr);
    }
  auto noise = base.sweep.noise;
  if (auto n = a.get("--noise")) {
    noise.clear();
    for (const auto& s : split(*n)) noise.push_back(parse_double("--noise", s, 0.0, 1.0));
  }
  int seeds = base.sweep.seeds;
  if (auto s = a.get("--seeds")) seeds = static_cast<int>(parse_double("--seeds", *s, 1, 100000));
  const unsigned jobs = a.get("--jobs")
                            ? static_cast<unsigned>(parse_double("--jobs", *a.get("--jobs"), 1, 64))
                            : std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  // Runs whose mean tracking error is above this [mm] are counted.
  std::optional<double> threshold;
  if (auto t = a.get("--threshold")) threshold = parse_double("--threshold", *t, 0.0, 1e6) * 1e-3;

  const bool tty = ::isatty(2) != 0;
  const auto progress = [tty](std::size_t d, std::size_t total) {
    // Redraw in place on a terminal; in a log, a line per tenth of the work.
    if (tty)
      std::fprintf(stderr, "\rsweep: %zu/%zu runs", d, total);
    else if (d == total || d % std::max<std::size_t>(1, total / 10) == 0)
      std::fprintf(stderr, "sweep: %zu/%zu runs\n", d, total);
    std::fflush(stderr);
  };
  std::vector<fbsched::report::SweepRow> rows;
  try {
    rows = fbsched::sim::sweep(base, reg, {policies, noise, seeds, jobs}, progress);
  } catch (...) {
    if (tty) std::fprintf(stderr, "\n");  // the error goes on a line of its own
    throw;
  }
  if (tty) std::fprintf(stderr, "\n");
  fbsched::report::print_sweep(std::cout, base.name, seeds, rows);
  const auto stats = fbsched::sim::sweep_stats(rows, base.scheduler.policy.u_ref, threshold);
  std::cout << "\n";
  fbsched::sim::print_tails(std::cout, stats, threshold);
  if (auto out = a.get("--out")) fbsched::report::write_sweep_csv(*out, rows);
  if (auto file = a.get("--stats")) fbsched::sim::write_stats_csv(*file, stats, threshold);
  return 0;
}

int cmd_policies() {
  for (const auto& n : fbsched::component::policy_registry().names()) std::cout << n << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << fbsched::version_text("fbsched");
    return 0;
  }
  const std::string cmd = args[0];
  args.erase(args.begin());
  try {
    if (cmd == "simulate") return cmd_simulate(args);
    if (cmd == "sweep") return cmd_sweep(args);
    if (cmd == "policies") return cmd_policies();
    if (cmd == "fuzzy-table") return fbsched::cli::fuzzy_table(args);
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    std::cerr << "fbsched: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fbsched: " << e.what() << "\n";
    return 1;
  }
}
