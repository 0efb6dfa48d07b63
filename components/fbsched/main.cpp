// SPDX-License-Identifier: Apache-2.0
// fbsched: the command-line front end (simulate, sweep, fuzzy-table, security init).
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

#include "fbsched/cli/fuzzy_table.hpp"
#include "fbsched/cli/security.hpp"
#include "fbsched/component/cli.hpp"
#include "fbsched/config/scenario.hpp"
#include "fbsched/nodes/composed.hpp"
#include "fbsched/nodes/policies.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/report/table.hpp"
#include "fbsched/report/trace_files.hpp"
#include "fbsched/sched/policies.hpp"
#include "fbsched/sim/simulate.hpp"
#include "fbsched/sim/sweep.hpp"
#include "fbsched/sim/sweep_stats.hpp"

namespace {

using fbsched::config::Scenario;

using fbsched::component::Cli;
using fbsched::component::UsageError;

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

void add_simulate(Cli& c) {
  c.positional("SCENARIO", "scenario file (YAML)")
      .option("--policy", "NAME",
              "scheduling policy (see fbsched policies), replaces the scenario's")
      .option("--policy-plugin", "FILE",
              "policy plug-in (shared library, docs/plugins.md): the run uses its policy unless "
              "--policy names another")
      .option("--noise", "R", "utilisation noise r in [0, 1], replaces the scenario's")
      .option("--seed", "N", "random seed, replaces the scenario's")
      .option("--out", "DIR", "output directory (default results/<scenario>-<policy>)")
      .flag("--no-jobs", "do not write jobs.csv (the kernel's job log)")
      .flag("--composed", "run the component nodes on one runtime over the in-process transport")
      .flag("--quiet", "print nothing on success (no results table)");
}

// --policy-plugin FILE (docs/plugins.md): loaded with the registry; the run
// uses its policy unless --policy names another.
void apply_plugin_option(const Cli& a, Scenario& sc) {
  fbsched::config::RunOverrides o;
  o.policy_plugin = a.get("--policy-plugin");
  fbsched::config::apply(sc, o);
}

int cmd_simulate(const Cli& a) {
  Scenario sc = fbsched::config::load_scenario(*a.get("SCENARIO"));
  apply_plugin_option(a, sc);
  const auto reg = fbsched::nodes::policy_registry(sc);
  if (auto p = a.get("--policy")) sc.scheduler.policy.name = *p;
  check_policy(sc, reg, a.has("--policy") ? "--policy" : nullptr);
  if (auto r = a.number("--noise", 0.0, 1.0)) sc.utilisation_noise = *r;
  if (auto s = a.uint("--seed")) sc.seed = *s;
  const std::filesystem::path out =
      a.get("--out").value_or("results/" + sc.name + "-" + sc.scheduler.policy.name);
  fbsched::sim::RunResult result;
  const fbsched::report::RunContext context;  // started now
  if (a.has("--composed")) {
    // The component nodes on one runtime over the in-process transport; their
    // logger writes the outputs.
    auto composed = fbsched::nodes::run_composed(sc, reg, {out, !a.has("--no-jobs")});
    for (const auto& n : composed.report.nodes)
      if (n.outcome != fbsched::node::NodeOutcome::completed &&
          n.outcome != fbsched::node::NodeOutcome::degraded &&
          n.outcome != fbsched::node::NodeOutcome::diverged)
        throw std::runtime_error("composed run: " + n.id + " " +
                                 std::string(fbsched::node::to_string(n.outcome)) +
                                 (n.message.empty() ? "" : ": " + n.message));
    if (!composed.result) throw std::runtime_error("composed run: the logger has no result");
    result = std::move(*composed.result);
  } else {
    // Streamed: each row goes to its file when it is final, so memory does not grow with
    // the duration, and what was written is on disk whatever stops the run.
    fbsched::report::TraceFileSink files(out);
    result = fbsched::sim::simulate_streamed(sc, reg, files, {!a.has("--no-jobs")});
    files.close();
    fbsched::report::write_summary(out, fbsched::report::summary_document(result, context));
  }
  if (!a.has("--quiet")) {
    fbsched::report::print_run(std::cout, result.summary);
    std::cout << "outputs: " << out.string() << "/\n";
  }
  // A result that is not valid never exits 0 (docs/cli.md).
  switch (result.summary.verdict.kind) {
    case fbsched::sim::Verdict::Kind::diverged:
      std::cerr << "fbsched simulate: " << result.summary.verdict.reason << "\n";
      return fbsched::component::kExitDiverged;
    case fbsched::sim::Verdict::Kind::degraded:
      std::cerr << "fbsched simulate: degraded: " << result.summary.verdict.reason << "\n";
      return fbsched::component::kExitDegraded;
    case fbsched::sim::Verdict::Kind::valid:
      break;
  }
  return 0;
}

void add_sweep(Cli& c) {
  c.positional("SCENARIO", "scenario file (YAML) with a sweep: block")
      .option("--policies", "A,B,...", "policies to compare, replaces sweep.policies")
      .option("--policy-plugin", "FILE",
              "policy plug-in (docs/plugins.md): its policy joins the sweep's policies unless "
              "--policies is given")
      .option("--noise", "R1,R2,...", "noise levels in [0, 1], replaces sweep.noise")
      .option("--seeds", "N", "seeds per (policy, noise) cell, replaces sweep.seeds")
      .option("--jobs", "J", "parallel runs, 1..64 (default: min(2, cores))")
      .option("--out", "FILE", "also write the table as CSV")
      .option("--threshold", "MM",
              "count the runs whose mean tracking error is above MM millimetres")
      .option("--stats", "FILE", "also write the tail statistics per cell as CSV")
      .flag("--quiet", "no progress lines on stderr");
}

int cmd_sweep(const Cli& a) {
  Scenario base = fbsched::config::load_scenario(*a.get("SCENARIO"));
  apply_plugin_option(a, base);
  const auto reg = fbsched::nodes::policy_registry(base);
  auto policies = base.sweep.policies;
  if (auto p = a.get("--policies"))
    policies = fbsched::component::split_list(*p);
  else if (!base.scheduler.policy_plugin.empty() &&
           std::find(policies.begin(), policies.end(), base.scheduler.policy.name) ==
               policies.end())
    policies.push_back(base.scheduler.policy.name);  // the plug-in's policy joins the sweep
  for (const auto& p : policies)
    if (!reg.contains(p)) {
      Scenario probe = base;
      probe.scheduler.policy.name = p;
      check_policy(probe, reg, a.has("--policies") ? "--policies" : nullptr);
    }
  auto noise = base.sweep.noise;
  if (auto n = a.get("--noise")) {
    noise.clear();
    for (const auto& s : fbsched::component::split_list(*n))
      noise.push_back(fbsched::component::parse_number("--noise", s, 0.0, 1.0));
  }
  int seeds = base.sweep.seeds;
  if (auto s = a.uint("--seeds", 100000)) {
    if (*s == 0) throw UsageError("--seeds: must be at least 1");
    seeds = static_cast<int>(*s);
  }
  const unsigned jobs = a.has("--jobs")
                            ? static_cast<unsigned>(*a.number("--jobs", 1, 64))
                            : std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  // Runs whose mean tracking error is above this [mm] are counted.
  std::optional<double> threshold;
  if (auto t = a.number("--threshold", 0.0, 1e6)) threshold = *t * 1e-3;

  const bool quiet = a.has("--quiet");
  const bool tty = !quiet && ::isatty(2) != 0;
  const auto progress = [tty, quiet](std::size_t d, std::size_t total) {
    if (quiet) return;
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
  if (auto file = a.get("--stats")) fbsched::report::write_stats_csv(*file, stats, threshold);
  return 0;
}

int cmd_policies(const Cli& a) {
  Scenario sc;
  apply_plugin_option(a, sc);
  const auto names = fbsched::nodes::policy_registry(sc).names();
  if (a.has("--names")) {
    for (const auto& n : names) std::cout << n << '\n';
    return 0;
  }
  std::size_t width = 0;
  for (const auto& n : names) width = std::max(width, n.size());
  for (const auto& n : names) {
    const std::string d = fbsched::nodes::policy_description(n);
    std::cout << n;
    if (!d.empty()) std::cout << std::string(width + 2 - n.size(), ' ') << d;
    std::cout << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Cli cli("fbsched",
          "fbsched: feedback scheduling of control tasks (Xia et al. 2008), simulated in one "
          "process.");
  cli.require_subcommand();
  auto simulate = cli.subcommand(
      "simulate", "Run one scenario and write its traces and summary.json (docs/outputs.md)");
  add_simulate(simulate);
  auto sweep = cli.subcommand(
      "sweep", "Run a scenario over policies x noise levels x seeds and print the mean costs");
  add_sweep(sweep);
  auto fuzzy_table = cli.subcommand(
      "fuzzy-table", "Compile a fuzzy design into the FFS look-up table and compare it");
  fbsched::cli::add_fuzzy_table(fuzzy_table);
  auto policies =
      cli.subcommand("policies", "List the scheduling policies, one per line with a description");
  policies.flag("--names", "print only the names (for scripts)")
      .option("--policy-plugin", "FILE", "also list a policy plug-in's policy (docs/plugins.md)");
  auto security = cli.subcommand("security", "DDS Security material (docs/security.md)");
  security.require_subcommand();
  auto security_init = security.subcommand(
      "init",
      "Create a CA, an identity per process of a deployment, and the signed governance and "
      "permissions documents");
  fbsched::cli::add_security_init(security_init);
  return fbsched::component::run(cli, argc, argv, [&] {
    if (security_init.chosen()) return fbsched::cli::security_init(security_init, std::cout);
    if (simulate.chosen()) return cmd_simulate(simulate);
    if (sweep.chosen()) return cmd_sweep(sweep);
    if (fuzzy_table.chosen()) return fbsched::cli::fuzzy_table(fuzzy_table, std::cout);
    return cmd_policies(policies);
  });
}
