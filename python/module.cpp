// SPDX-License-Identifier: Apache-2.0
// fbsched._fbsched: the in-process runner and the sweep for Python
// (docs/python.md). The fbsched package (fbsched/__init__.py) wraps it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/nodes/policies.hpp"
#include "fbsched/plugin/loader.hpp"
#include "fbsched/sim/simulate.hpp"
#include "fbsched/sim/sweep.hpp"
#include "fbsched/version.hpp"

namespace py = pybind11;

namespace {

using namespace fbsched;

template <typename T>
py::array_t<T> array(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

// A column of strings as a numpy unicode array.
py::object strings(const std::vector<std::string>& v) {
  return py::module_::import("numpy").attr("array")(py::cast(v), "U");
}

std::vector<double> seconds(const std::vector<kernel::Time>& t) {
  std::vector<double> s;
  s.reserve(t.size());
  for (auto x : t) s.push_back(kernel::to_seconds(x));
  return s;
}

// The scenario a call names: a file, or YAML text (with `name` and `base_dir`
// for messages and relative paths), with the overrides applied and its
// plug-in loaded.
struct Loaded {
  config::Scenario scenario;
  sched::PolicyRegistry registry;
};

Loaded load(const std::optional<std::string>& file, const std::optional<std::string>& yaml,
            const std::string& name, const std::string& base_dir, const config::RunOverrides& o) {
  if (file.has_value() == yaml.has_value())
    throw py::value_error("give exactly one of a scenario file or yaml=TEXT");
  config::Scenario sc =
      file ? config::load_scenario(*file) : config::parse_scenario(*yaml, name, base_dir);
  config::apply(sc, o);
  auto reg = nodes::policy_registry(sc);
  if (!reg.contains(sc.scheduler.policy.name)) (void)reg.create(sc.scheduler.policy);  // throws
  return {std::move(sc), std::move(reg)};
}

config::RunOverrides overrides(const std::optional<std::string>& policy,
                               const std::optional<double>& noise,
                               const std::optional<std::uint64_t>& seed,
                               const std::optional<double>& duration,
                               const std::optional<std::string>& policy_plugin) {
  config::RunOverrides o;
  o.policy = policy;
  if (noise && !(*noise >= 0.0 && *noise <= 1.0))
    throw py::value_error("noise r must be in [0, 1]");
  o.noise = noise;
  o.seed = seed;
  if (duration && !(*duration > 0.0 && *duration <= 1e6))
    throw py::value_error("duration must be in (0, 1e6] seconds");
  o.duration = duration;
  if (policy_plugin) o.policy_plugin = *policy_plugin;
  return o;
}

// NaN stands for JSON's null (a figure with no value).
py::dict summary(const sim::Summary& s) {
  py::dict d;
  d["scenario"] = s.scenario;
  d["policy"] = s.policy;
  d["noise"] = s.noise;
  d["seed"] = s.seed;
  d["duration"] = s.duration;
  py::dict err;
  err["mean"] = s.mean_error;
  err["max"] = s.max_error;
  err["per_second"] = array(s.error_per_second);
  d["error"] = err;
  py::dict u;
  u["actual_per_second"] = array(s.actual_utilisation_per_second);
  u["measured_per_second"] = array(s.measured_utilisation_per_second);
  d["utilisation"] = u;
  py::list tasks;
  for (const auto& t : s.tasks) {
    py::dict td;
    td["name"] = t.name;
    td["jobs"] = t.jobs;
    td["completed"] = t.completed;
    td["deadline_misses"] = t.deadline_misses;
    td["misses_per_second"] = array(t.misses_per_second);
    tasks.append(td);
  }
  d["tasks"] = tasks;
  py::dict fs;
  fs["invocations"] = s.invocations;
  fs["rejected_commands"] = s.rejected_commands;
  fs["unanswered_reports"] = s.unanswered_reports;
  fs["foreign_commands"] = s.foreign_commands;
  d["scheduler"] = fs;
  return d;
}

// The traces, one dict of columns per CSV file, named as the CSV header names them.
py::dict traces(const sim::RunResult& r) {
  py::dict out;
  {
    py::dict c;
    c["t"] = array(seconds(r.grid_t));
    for (std::size_t l = 0; l < r.loop_names.size(); ++l)
      c[py::str("pos_" + r.loop_names[l])] = array(r.position[l]);
    for (std::size_t l = 0; l < r.loop_names.size(); ++l)
      c[py::str("ref_" + r.loop_names[l])] = array(r.reference[l]);
    c["err"] = array(r.error);
    out["trajectory"] = c;
  }
  {
    const std::size_t n = r.invocations.size();
    std::vector<std::uint64_t> seq(n);
    std::vector<double> t(n), um(n), ua(n);
    std::vector<std::string> outcome(n), by(n);
    std::vector<std::vector<double>> h(r.control_names.size(), std::vector<double>(n, NAN));
    for (std::size_t k = 0; k < n; ++k) {
      const auto& inv = r.invocations[k];
      seq[k] = inv.seq;
      t[k] = kernel::to_seconds(inv.t);
      um[k] = inv.measured_utilisation;
      ua[k] = inv.actual_utilisation;
      outcome[k] = sim::to_string(inv.outcome);
      by[k] = inv.commanded_by;
      for (std::size_t i = 0; i < h.size() && i < inv.periods.size(); ++i) h[i][k] = inv.periods[i];
    }
    py::dict c;
    c["seq"] = array(seq);
    c["t"] = array(t);
    c["u_measured"] = array(um);
    c["u_actual"] = array(ua);
    c["outcome"] = strings(outcome);
    c["commanded_by"] = strings(by);
    for (std::size_t i = 0; i < h.size(); ++i) c[py::str("h_" + r.control_names[i])] = array(h[i]);
    out["scheduler"] = c;
  }
  {
    std::vector<double> t;
    std::vector<std::vector<double>> h(r.control_names.size());
    for (const auto& p : r.periods) {
      t.push_back(kernel::to_seconds(p.t));
      for (std::size_t i = 0; i < h.size(); ++i)
        h[i].push_back(i < p.periods.size() ? p.periods[i] : NAN);
    }
    py::dict c;
    c["t"] = array(t);
    for (std::size_t i = 0; i < h.size(); ++i) c[py::str("h_" + r.control_names[i])] = array(h[i]);
    out["periods"] = c;
  }
  {
    std::vector<double> t0, t1, u;
    for (const auto& w : r.windows) {
      t0.push_back(kernel::to_seconds(w.t0));
      t1.push_back(kernel::to_seconds(w.t1));
      u.push_back(w.busy_fraction);
    }
    py::dict c;
    c["t0"] = array(t0);
    c["t1"] = array(t1);
    c["u_actual"] = array(u);
    out["utilisation"] = c;
  }
  {
    const std::size_t n = r.jobs.size();
    std::vector<double> t(n);
    std::vector<std::string> task(n), event(n);
    std::vector<std::uint64_t> job(n);
    for (std::size_t k = 0; k < n; ++k) {
      const auto& e = r.jobs[k];
      t[k] = kernel::to_seconds(e.t);
      task[k] = r.task_names.at(e.task);
      job[k] = e.job;
      event[k] = kernel::to_string(e.kind);
    }
    py::dict c;
    c["t"] = array(t);
    c["task"] = strings(task);
    c["job"] = array(job);
    c["event"] = strings(event);
    out["jobs"] = c;
  }
  out["summary"] = summary(r.summary);
  out["loops"] = r.loop_names;
  out["tasks"] = r.task_names;
  out["control_tasks"] = r.control_names;
  return out;
}

}  // namespace

PYBIND11_MODULE(_fbsched, m) {
  m.doc() = "fbsched's in-process runner and sweep (docs/python.md)";
  m.attr("__version__") = std::string(kVersion);
  m.attr("git_commit") = std::string(kGitCommit);
  py::register_exception<config::ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<sched::PolicyError>(m, "PolicyError", PyExc_ValueError);
  py::register_exception<plugin::PluginError>(m, "PluginError", PyExc_RuntimeError);

  m.def(
      "policies",
      [](const std::optional<std::string>& policy_plugin) {
        config::Scenario sc;
        if (policy_plugin) sc.scheduler.policy_plugin = *policy_plugin;
        return nodes::policy_registry(sc).names();
      },
      py::arg("policy_plugin") = py::none(),
      "The policies this build knows, with a plug-in's if one is given.");

  m.def(
      "simulate",
      [](const std::optional<std::string>& file, const std::optional<std::string>& yaml,
         const std::string& name, const std::string& base_dir,
         const std::optional<std::string>& policy, const std::optional<double>& noise,
         const std::optional<std::uint64_t>& seed, const std::optional<double>& duration,
         const std::optional<std::string>& policy_plugin, bool log_jobs) {
        auto in = load(file, yaml, name, base_dir,
                       overrides(policy, noise, seed, duration, policy_plugin));
        sim::RunResult r;
        {
          const py::gil_scoped_release unlocked;
          r = sim::simulate(in.scenario, in.registry, {log_jobs});
        }
        return traces(r);
      },
      py::arg("file") = py::none(), py::arg("yaml") = py::none(), py::arg("name") = "<yaml>",
      py::arg("base_dir") = "", py::arg("policy") = py::none(), py::arg("noise") = py::none(),
      py::arg("seed") = py::none(), py::arg("duration") = py::none(),
      py::arg("policy_plugin") = py::none(), py::arg("log_jobs") = true);

  m.def(
      "sweep",
      [](const std::optional<std::string>& file, const std::optional<std::string>& yaml,
         const std::string& name, const std::string& base_dir,
         const std::optional<std::vector<std::string>>& policies,
         const std::optional<std::vector<double>>& noise, const std::optional<int>& seeds,
         const std::optional<std::uint64_t>& seed, const std::optional<double>& duration,
         const std::optional<std::string>& policy_plugin, unsigned jobs) {
        auto in = load(file, yaml, name, base_dir,
                       overrides(std::nullopt, std::nullopt, seed, duration, policy_plugin));
        const auto& sc = in.scenario;
        sim::SweepSpec spec{policies.value_or(sc.sweep.policies), noise.value_or(sc.sweep.noise),
                            seeds.value_or(sc.sweep.seeds), jobs};
        if (!policies && !sc.scheduler.policy_plugin.empty() &&
            std::find(spec.policies.begin(), spec.policies.end(), sc.scheduler.policy.name) ==
                spec.policies.end())
          spec.policies.push_back(sc.scheduler.policy.name);  // the plug-in's policy joins
        if (spec.seeds < 1) throw py::value_error("seeds must be at least 1");
        for (double r : spec.noise)
          if (!(r >= 0.0 && r <= 1.0)) throw py::value_error("noise r must be in [0, 1]");
        for (const auto& p : spec.policies)
          if (!in.registry.contains(p)) {
            sched::PolicySpec probe;
            probe.name = p;
            (void)in.registry.create(probe);  // throws PolicyError listing the known ones
          }
        std::vector<sim::SweepRow> rows;
        {
          const py::gil_scoped_release unlocked;
          rows = sim::sweep(sc, in.registry, spec);
        }
        py::list out;
        for (const auto& row : rows) {
          py::dict d;
          d["policy"] = row.policy;
          d["noise"] = row.noise;
          std::vector<std::uint64_t> s;
          std::vector<double> mean, max;
          py::list summaries;
          for (const auto& run : row.runs) {
            s.push_back(run.seed);
            mean.push_back(run.mean_error);
            max.push_back(run.max_error);
            summaries.append(summary(run));
          }
          d["seeds"] = array(s);
          d["mean_error"] = array(mean);
          d["max_error"] = array(max);
          d["summaries"] = summaries;
          out.append(d);
        }
        return out;
      },
      py::arg("file") = py::none(), py::arg("yaml") = py::none(), py::arg("name") = "<yaml>",
      py::arg("base_dir") = "", py::arg("policies") = py::none(), py::arg("noise") = py::none(),
      py::arg("seeds") = py::none(), py::arg("seed") = py::none(), py::arg("duration") = py::none(),
      py::arg("policy_plugin") = py::none(), py::arg("jobs") = 1u);
}
