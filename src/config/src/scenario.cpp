// SPDX-License-Identifier: Apache-2.0
#include "fbsched/config/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

namespace fbsched::config {

namespace {

bool positive(double v) {
  return v > 0.0;
}
bool non_negative(double v) {
  return v >= 0.0;
}

// A figure for messages, 6 significant digits: 1e7, 86400, 0.001, 1e-5, 6.5535e7.
std::string figure(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  std::string s = buf;
  // Exponents without '+' and leading zeros: 1e+07 -> 1e7, 1e-05 -> 1e-5.
  if (const auto e = s.find('e'); e != std::string::npos) {
    std::size_t i = e + 1;
    if (s[i] == '+') {
      s.erase(i, 1);
    } else if (s[i] == '-') {
      ++i;
    }
    while (i + 1 < s.size() && s[i] == '0') s.erase(i, 1);
  }
  return s;
}

// Seconds, as the limits name them: "1e-5 s", "0.001 s".
std::string seconds(double v) {
  return figure(v) + " s";
}

bool period_ok(double v) {
  return v >= Limits::min_period && v <= Limits::max_period;
}
const std::string& period_rule() {
  static const std::string r =
      "must be in [" + seconds(Limits::min_period) + ", " + seconds(Limits::max_period) + "]";
  return r;
}

constexpr std::int64_t kMinPriority = -1'000'000, kMaxPriority = 1'000'000;

class Parser {
 public:
  explicit Parser(std::filesystem::path base) : base_(std::move(base)) {}

  [[nodiscard]] std::filesystem::path path(const std::string& p) const {
    const std::filesystem::path fp(p);
    return fp.is_relative() && !base_.empty() ? base_ / fp : fp;
  }

  // `a` holds transfer_function or state_space; `only` says it holds nothing else.
  static core::StateSpace plant(const Node& a, bool only) {
    if (only) a.expect_map({"transfer_function", "state_space"});
    const Node tf = a["transfer_function"];
    const Node ss = a["state_space"];
    if (tf.defined() == ss.defined())
      a.fail("give exactly one of transfer_function or state_space");
    try {
      if (tf) {
        tf.expect_map({"num", "den"});
        // A plant of order n has n + 1 denominator coefficients.
        return core::from_transfer_function(
            tf["num"].require().expect_list(Limits::max_states + 1).numbers(),
            tf["den"].require().expect_list(Limits::max_states + 1).numbers());
      }
      ss.expect_map({"A", "B", "C", "D"});
      core::StateSpace m;
      m.A = matrix(ss["A"]);
      m.B = matrix(ss["B"]);
      m.C = matrix(ss["C"]);
      const Node d = ss["D"];
      m.D = d ? matrix(d) : Eigen::MatrixXd::Zero(m.C.rows(), m.B.cols());
      core::validate(m);
      if (m.B.cols() > static_cast<Eigen::Index>(Limits::max_signals))
        ss["B"].fail("at most " + std::to_string(Limits::max_signals) + " inputs");
      if (m.C.rows() > static_cast<Eigen::Index>(Limits::max_signals))
        ss["C"].fail("at most " + std::to_string(Limits::max_signals) + " outputs");
      return m;
    } catch (const core::ModelError& e) {
      a.fail(e.what());
    }
  }

  static Eigen::MatrixXd matrix(const Node& a) {
    a.require();
    if (!a.is_sequence() || a.size() == 0) a.fail("expected a list of rows");
    a.expect_list(Limits::max_states);
    std::vector<std::vector<double>> rows;
    for (const Node& r : a.items()) rows.push_back(r.expect_list(Limits::max_states).numbers());
    Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(rows[0].size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].size() != rows[0].size()) a[i].fail("rows have different lengths");
      for (std::size_t j = 0; j < rows[i].size(); ++j)
        m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
    return m;
  }

  static core::PidParams pid(const Node& a, core::PidParams p) {
    a.expect_map({"K", "Ti", "Td", "beta", "N", "derivative", "initial", "h"});
    p.K = a["K"].number_or(p.K);
    p.Ti = a["Ti"].number_or(p.Ti, non_negative, "must be >= 0 (0 disables)");
    p.Td = a["Td"].number_or(p.Td, non_negative, "must be >= 0 (0 disables)");
    p.beta = a["beta"].number_or(p.beta);
    p.N = a["N"].number_or(p.N, positive, "must be > 0");
    if (const Node d = a["derivative"])
      p.derivative = d.choice<core::DerivativeOn>(
          {{"measurement", core::DerivativeOn::measurement}, {"error", core::DerivativeOn::error}});
    if (const Node n = a["initial"])
      p.initial = n.choice<core::PidInitial>(
          {{"zero", core::PidInitial::zero}, {"bumpless", core::PidInitial::bumpless}});
    if (const Node n = a["h"])
      p.h = n.choice<core::PidPeriod>(
          {{"assigned", core::PidPeriod::assigned}, {"measured", core::PidPeriod::measured}});
    return p;
  }

  static core::ExecProfile exec(const Node& a, double variance) {
    a.expect_map({"times", "mean", "interpolate"});
    const Node times = a["times"];
    const Node mean = a["mean"].require();
    if (times) times.expect_list(Limits::max_segments);
    const std::vector<double> m = mean.expect_list(Limits::max_segments).numbers();
    const std::vector<double> t = times ? times.numbers() : std::vector<double>{0.0};
    if (t.size() != m.size())
      a.fail("times and mean must have the same length (" + std::to_string(t.size()) + " vs " +
             std::to_string(m.size()) + ")");
    if (t.empty() || t[0] != 0.0) times.fail("must start at 0");
    core::ExecProfile p;
    p.noise_variance = variance;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (i > 0 && !(t[i] > t[i - 1])) times[i].fail("times must increase strictly");
      if (!(m[i] >= 0.0)) mean[i].fail("execution times must be >= 0");
      p.segments.push_back({t[i], m[i]});
    }
    if (const Node n = a["interpolate"])
      p.linear = n.choice<bool>({{"step", false}, {"linear", true}});
    return p;
  }

  // `load: {profile: paper | step | ramp150 | bursty, exec_scale: s}`, applied
  // to the tasks' tables (already read) and the FS job.
  static void load(const Node& a, Scenario& sc) {
    a.expect_map({"profile", "exec_scale"});
    if (const Node p = a["profile"])
      sc.load.profile = p.choice<LoadProfile>({{"paper", LoadProfile::paper},
                                               {"step", LoadProfile::step},
                                               {"ramp150", LoadProfile::ramp150},
                                               {"bursty", LoadProfile::bursty}});
    sc.load.exec_scale = a["exec_scale"].number_or(
        sc.load.exec_scale, [](double v) { return v > 0.0 && v <= 100.0; }, "must be in (0, 100]");
    const double d = sc.duration;
    double u_lo = 0.0;  // nominal load at t = 0
    for (const auto& t : sc.tasks) u_lo += t.exec.segments.front().mean / t.period;
    if (sc.load.profile == LoadProfile::ramp150 && !(u_lo > 0.0))
      a["profile"].fail("ramp150 scales the load at t = 0, which is zero here");
    for (auto& t : sc.tasks) {
      auto& segs = t.exec.segments;
      const double lo = segs.front().mean;
      double hi = lo;
      for (const auto& g : segs) hi = std::max(hi, g.mean);
      switch (sc.load.profile) {
        case LoadProfile::paper:
          break;
        case LoadProfile::step:
          segs = {{0.0, lo}, {d / 4.0, hi}, {3.0 * d / 4.0, lo}};
          t.exec.linear = false;
          break;
        case LoadProfile::ramp150:
          segs = {{0.0, lo}, {d, lo * 1.5 / u_lo}};
          t.exec.linear = true;
          break;
        case LoadProfile::bursty:
          t.exec.linear = false;
          if (t.kind == TaskKind::control) {
            segs = {{0.0, hi}};
            break;
          }
          segs = {{0.0, lo}};
          // Bursts [0.2 + 0.3 k, 0.3 + 0.3 k), in tenths so the instants are exact.
          for (int k = 0; (2.0 + 3.0 * k) / 10.0 < d; ++k) {
            segs.push_back({(2.0 + 3.0 * k) / 10.0, hi});
            if ((3.0 + 3.0 * k) / 10.0 < d) segs.push_back({(3.0 + 3.0 * k) / 10.0, lo});
          }
          break;
      }
      if (sc.load.exec_scale != 1.0)
        for (auto& g : segs) g.mean *= sc.load.exec_scale;
    }
    if (sc.load.exec_scale != 1.0) {
      sc.scheduler.exec_time *= sc.load.exec_scale;
      if (!(sc.scheduler.exec_time < sc.scheduler.period))
        a["exec_scale"].fail("makes the FS job (" + std::to_string(sc.scheduler.exec_time) +
                             " s) no shorter than the scheduler period");
    }
  }

  static TargetSpec target(const Node& a, std::size_t dims) {
    a.expect_map({"arc", "waypoints", "sine"});
    if (a.size() != 1) a.fail("give exactly one of arc, waypoints or sine");
    if (const Node arc = a["arc"]) {
      arc.expect_map({"centre", "radius", "start_angle", "end_angle", "start_time", "duration"});
      core::ArcSpec s;
      if (const Node c = arc["centre"]) {
        const auto v = c.numbers();
        if (v.size() != 2) c.fail("expected [x, y]");
        s.cx = v[0];
        s.cy = v[1];
      }
      constexpr double deg = std::numbers::pi / 180.0;
      s.radius = arc["radius"].number_or(s.radius, positive, "must be > 0");
      s.start_angle = arc["start_angle"].number_or(180.0) * deg;
      s.end_angle = arc["end_angle"].number_or(0.0) * deg;
      s.t0 = arc["start_time"].number_or(0.0);
      s.duration = arc["duration"].number_or(s.duration, positive, "must be > 0");
      if (dims != 2)
        arc.fail("an arc has 2 coordinates but there are " + std::to_string(dims) + " loops");
      return s;
    }
    if (const Node w = a["waypoints"]) {
      if (!w.is_sequence() || w.size() == 0) w.fail("expected a list of {t, p}");
      w.expect_list(Limits::max_waypoints);
      std::vector<core::Waypoint> pts;
      for (const Node& it : w.items()) {
        it.expect_map({"t", "p"});
        core::Waypoint p{it["t"].require().number(), it["p"].numbers()};
        if (p.p.size() != dims)
          it.fail("point has " + std::to_string(p.p.size()) + " coordinates, expected " +
                  std::to_string(dims));
        if (!pts.empty() && !(p.t > pts.back().t)) it["t"].fail("times must increase strictly");
        pts.push_back(std::move(p));
      }
      return pts;
    }
    const Node s = a["sine"];
    if (!s.is_sequence() || s.size() != dims)
      s.fail("expected a list with one {offset, amplitude, frequency, phase} per loop");
    std::vector<core::SineAxis> axes;
    for (const Node& it : s.items()) {
      it.expect_map({"offset", "amplitude", "frequency", "phase"});
      axes.push_back({it["offset"].number_or(0.0), it["amplitude"].number_or(0.0),
                      it["frequency"].number_or(0.0, non_negative, "must be >= 0"),
                      it["phase"].number_or(0.0)});
    }
    return axes;
  }

  void loops(const Node& top, Scenario& sc) const {
    // Plant: a default model, then one entry per loop that may override it.
    std::optional<core::StateSpace> default_plant;
    if (const Node p = top["plant"]) default_plant = plant(p, true);
    const Node loops = top["loops"].require();
    if (!loops.is_sequence() || loops.size() == 0) loops.fail("expected a non-empty list");
    loops.expect_list(Limits::max_loops);
    std::set<std::string> names;
    for (std::size_t i = 0; i < loops.size(); ++i) {
      const Node l = loops[i];
      l.expect_map({"name", "transfer_function", "state_space", "initial_state"});
      LoopSpec ls;
      ls.name = l["name"].is_null() ? "loop" + std::to_string(i)
                                    : l["name"].name(Limits::max_name, "loop name");
      if (!names.insert(ls.name).second) l["name"].fail("duplicate loop name '" + ls.name + "'");
      if (l["transfer_function"] || l["state_space"]) {
        ls.plant = plant(l, false);
      } else if (default_plant) {
        ls.plant = *default_plant;
      } else {
        l.fail("no plant: give transfer_function/state_space here or a top-level plant");
      }
      if (const Node x0 = l["initial_state"]) {
        ls.initial_state = x0.numbers();
        if (static_cast<Eigen::Index>(ls.initial_state.size()) != ls.plant.states())
          x0.fail("expected " + std::to_string(ls.plant.states()) + " entries");
      }
      sc.loops.push_back(std::move(ls));
    }
  }

  static void tasks(const Node& top, double variance, Scenario& sc) {
    core::PidParams default_pid;
    if (const Node p = top["pid"]) default_pid = pid(p, default_pid);
    const Node tasks = top["tasks"].require();
    if (!tasks.is_sequence() || tasks.size() == 0) tasks.fail("expected a non-empty list");
    tasks.expect_list(Limits::max_tasks);
    std::set<std::string> names;
    std::vector<bool> loop_used(sc.loops.size(), false);
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const Node t = tasks[i];
      t.expect_map(
          {"name", "kind", "loop", "period", "h_min", "h_max", "priority", "exec_time", "pid"});
      TaskSpec ts;
      ts.name = t["name"].is_null() ? "task" + std::to_string(i + 1)
                                    : t["name"].name(Limits::max_name, "task name");
      if (!names.insert(ts.name).second) t["name"].fail("duplicate task name '" + ts.name + "'");
      if (const Node k = t["kind"])
        ts.kind = k.choice<TaskKind>({{"control", TaskKind::control}, {"other", TaskKind::other}});
      ts.period = t["period"].require().number(period_ok, period_rule());
      const Node prio = t["priority"];
      ts.priority = prio ? static_cast<int>(prio.integer(kMinPriority, kMaxPriority))
                         : static_cast<int>(i + 1);
      ts.exec = exec(t["exec_time"].require(), variance);
      if (ts.kind == TaskKind::control) {
        const Node l = t["loop"].require("a control task needs a loop");
        const std::string ln = l.text();
        std::size_t idx = sc.loops.size();
        for (std::size_t k = 0; k < sc.loops.size(); ++k)
          if (sc.loops[k].name == ln) idx = k;
        if (idx == sc.loops.size()) l.fail("no loop named " + quote(ln));
        if (loop_used[idx]) l.fail("loop " + quote(ln) + " already has a control task");
        loop_used[idx] = true;
        ts.loop = idx;
        ts.h_max = t["h_max"].number_or(
            ts.period, [&](double v) { return v >= ts.period && v <= Limits::max_period; },
            "h_max must be >= the nominal period and at most " + seconds(Limits::max_period));
        ts.h_min = h_min(t["h_min"], ts);
        ts.pid = default_pid;
        if (const Node p = t["pid"]) ts.pid = pid(p, default_pid);
      } else {
        for (const char* k : {"loop", "h_min", "h_max", "pid"})
          if (const Node n = t[k]) n.fail("only control tasks take this key");
      }
      sc.tasks.push_back(std::move(ts));
    }
    const Node loops = top["loops"];
    for (std::size_t k = 0; k < sc.loops.size(); ++k)
      if (!loop_used[k]) loops[k].fail("loop has no control task");
  }

  // A control task's h_min: given (in (0, period]), else the smallest mean
  // execution time of its table (a shorter period is infeasible at every time).
  static double h_min(const Node& n, const TaskSpec& ts) {
    double fallback = ts.period;
    for (const auto& seg : ts.exec.segments) fallback = std::min(fallback, seg.mean);
    return n.number_or(
        fallback, [&](double v) { return v > 0.0 && v <= ts.period; },
        "h_min must be > 0 and at most the nominal period");
  }

  void scheduler(const Node& s, Scenario& sc) const {
    s.expect_map({"policy", "u_ref", "period", "exec_time", "priority", "table", "design", "gains",
                  "first_ec", "fcu", "elastic", "exec_lambda"});
    auto& p = sc.scheduler.policy;
    if (const Node n = s["policy"]) {
      sc.scheduler.policy_line = n.line();
      if (n.is_map()) {
        // {plugin: FILE}: the plug-in names the policy when it is loaded.
        n.expect_map({"plugin"});
        const std::string file = n["plugin"].require("expected {plugin: FILE}").text();
        if (file.empty()) n["plugin"].fail("expected the plug-in's file");
        sc.scheduler.policy_plugin = path(file);
        p.name.clear();
      } else {
        p.name = n.text();
      }
    }
    p.u_ref = s["u_ref"].number_or(
        p.u_ref, [](double v) { return v > 0.0 && v <= 1.0; }, "U_R must lie in (0, 1]");
    sc.scheduler.period = s["period"].number_or(sc.scheduler.period, period_ok, period_rule());
    sc.scheduler.exec_time = s["exec_time"].number_or(
        sc.scheduler.exec_time, [&](double v) { return v >= 0.0 && v < sc.scheduler.period; },
        "must be >= 0 and below the scheduler period");
    if (const Node pr = s["priority"])
      sc.scheduler.priority = static_cast<int>(pr.integer(kMinPriority, kMaxPriority));
    if (const Node n = s["first_ec"])
      p.first_ec = n.choice<sched::FirstEc>(
          {{"zero", sched::FirstEc::zero}, {"error", sched::FirstEc::error}});
    const std::string table = s["table"].text_or("paper");
    p.table = table == "paper" ? table : path(table).string();
    const std::string design = s["design"].text_or("");
    p.design = design.empty() ? design : path(design).string();
    if (const Node g = s["gains"]) {
      g.expect_map({"ge", "gec", "grf"});
      p.ge = g["ge"].number_or(p.ge, positive, "must be > 0");
      p.gec = g["gec"].number_or(p.gec, positive, "must be > 0");
      p.grf = g["grf"].number_or(p.grf, positive, "must be > 0");
    }
    // The classic policies' settings (docs/policies.md).
    if (const Node f = s["fcu"]) {
      f.expect_map({"kp", "ki"});
      p.fcu_kp = f["kp"].number_or(
          p.fcu_kp, [](double v) { return v >= 0.0 && v <= 10.0; }, "must be in [0, 10]");
      p.fcu_ki = f["ki"].number_or(
          p.fcu_ki, [](double v) { return v > 0.0 && v <= 10.0; }, "must be in (0, 10]");
    }
    if (const Node e = s["elastic"]) {
      e.expect_map({"coefficients"});
      if (const Node c = e["coefficients"]) {
        p.elastic = c.numbers();
        for (std::size_t i = 0; i < p.elastic.size(); ++i)
          if (!(p.elastic[i] >= 0.0 && p.elastic[i] <= 1e6)) c[i].fail("must be in [0, 1e6]");
        if (p.elastic.size() != sc.control_tasks().size())
          c.fail("expected one coefficient per control task (" +
                 std::to_string(sc.control_tasks().size()) + ")");
      }
    }
    p.exec_lambda = s["exec_lambda"].number_or(
        p.exec_lambda, [](double v) { return v >= 0.0 && v < 1.0; }, "must be in [0, 1)");
  }

  // `scheduling: fixed-priority | edf`, or the map {policy: ..., set_period: keep-release |
  // retime}.
  static void scheduling(const Node& s, Scenario& sc) {
    const auto policy = [&](const Node& n) {
      sc.scheduling =
          n.choice<kernel::Scheduling>({{"fixed-priority", kernel::Scheduling::fixed_priority},
                                        {"edf", kernel::Scheduling::edf}});
    };
    if (!s.is_map()) {
      policy(s);
      return;
    }
    s.expect_map({"policy", "set_period"});
    if (const Node p = s["policy"]) policy(p);
    if (const Node n = s["set_period"])
      sc.set_period =
          n.choice<kernel::SetPeriod>({{"keep-release", kernel::SetPeriod::keep_release},
                                       {"retime", kernel::SetPeriod::retime}});
  }

  static void sweep(const Node& sw, Scenario& sc) {
    sw.expect_map({"policies", "noise", "seeds"});
    if (const Node ps = sw["policies"]) {
      if (!ps.is_sequence()) ps.fail("expected a list of policy names");
      sc.sweep.policies = ps.expect_list(Limits::max_sweep_values).texts();
    }
    if (const Node n = sw["noise"]) {
      sc.sweep.noise = n.expect_list(Limits::max_sweep_values).numbers();
      for (std::size_t i = 0; i < sc.sweep.noise.size(); ++i)
        if (!(sc.sweep.noise[i] >= 0.0 && sc.sweep.noise[i] <= 1.0))
          n[i].fail("noise r must be in [0, 1]");
    }
    if (const Node n = sw["seeds"]) sc.sweep.seeds = static_cast<int>(n.integer(1, 100000));
  }

  Scenario scenario(const Node& top) const {
    if (top.is_null()) top.fail("file is empty");
    top.expect_map({"name", "duration", "seed", "scheduling", "noise", "exec_noise_variance",
                    "metrics", "plant", "loops", "pid", "target", "tasks", "scheduler", "load",
                    "sweep"});
    Scenario sc;
    if (const Node n = top["name"]; !n.is_null())
      sc.name = n.name(Limits::max_scenario_name, "scenario name");
    sc.duration = top["duration"].number_or(
        sc.duration, [](double v) { return v > 0.0 && v <= Limits::max_duration; },
        "must be in (0, " + figure(Limits::max_duration) + "] seconds");
    if (const Node s = top["seed"]) sc.seed = static_cast<std::uint64_t>(s.integer(0));
    if (const Node s = top["scheduling"]) scheduling(s, sc);
    sc.utilisation_noise = top["noise"].number_or(
        0.0, [](double v) { return v >= 0.0 && v <= 1.0; },
        "utilisation noise r must be in [0, 1]");
    const double variance = top["exec_noise_variance"].number_or(
        0.01, [](double v) { return v >= 0.0 && v < 1.0; }, "must be in [0, 1)");

    if (const Node m = top["metrics"]) {
      m.expect_map({"sample_period", "window", "diverge_above"});
      sc.diverge_above = m["diverge_above"].number_or(
          sc.diverge_above, [](double v) { return v > 0.0 && v <= 1e9; }, "must be in (0, 1e9] m");
      sc.sample_period = m["sample_period"].number_or(
          sc.sample_period, [](double v) { return v >= Limits::min_sample_period; },
          "must be at least " + seconds(Limits::min_sample_period));
      sc.window = m["window"].number_or(
          sc.window,
          [](double v) {
            const double k = std::round(1.0 / v);
            return v >= Limits::min_window && v <= 1.0 && std::abs(k * v - 1.0) < 1e-9;
          },
          "must divide 1 s and be at least " + seconds(Limits::min_window));
    }
    if (sc.sample_period > sc.duration)
      top["metrics"]["sample_period"].fail("exceeds the duration");

    loops(top, sc);
    tasks(top, variance, sc);
    sc.target = target(top["target"].require(), sc.loops.size());
    if (const Node s = top["scheduler"]) scheduler(s, sc);
    for (std::size_t i : sc.control_tasks()) {
      sc.scheduler.policy.h_max.push_back(sc.tasks[i].h_max);
      sc.scheduler.policy.h_nominal.push_back(sc.tasks[i].period);
    }
    if (const Node l = top["load"]) load(l, sc);
    if (const Node sw = top["sweep"]) sweep(sw, sc);
    if (const std::string why = run_size_problem(sc); !why.empty()) {
      // At the duration if the file gives one (the message names the other factor),
      // else at the metrics key that makes the run too large, else at the tasks.
      const Node d = top["duration"];
      const Node sp = top["metrics"]["sample_period"];
      const Node w = top["metrics"]["window"];
      if (d.defined()) d.fail(why);
      if (why.find("grid points") != std::string::npos && sp.defined()) sp.fail(why);
      if (why.find("windows") != std::string::npos && w.defined()) w.fail(why);
      top["tasks"].fail(why);
    }
    return sc;
  }

 private:
  std::filesystem::path base_;
};

}  // namespace

const char* to_string(LoadProfile p) noexcept {
  switch (p) {
    case LoadProfile::paper:
      return "paper";
    case LoadProfile::step:
      return "step";
    case LoadProfile::ramp150:
      return "ramp150";
    case LoadProfile::bursty:
      return "bursty";
  }
  return "?";
}

std::vector<std::size_t> Scenario::control_tasks() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (tasks[i].kind == TaskKind::control) out.push_back(i);
  return out;
}

std::unique_ptr<core::Trajectory> Scenario::make_target() const {
  return std::visit(
      [](const auto& t) -> std::unique_ptr<core::Trajectory> {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, core::ArcSpec>)
          return core::make_arc(t);
        else if constexpr (std::is_same_v<T, std::vector<core::Waypoint>>)
          return core::make_waypoints(t);
        else
          return core::make_sines(t);
      },
      target);
}

Scenario parse_scenario(const std::string& yaml, const std::string& name,
                        const std::filesystem::path& base_dir) {
  return Parser(base_dir).scenario(parse_yaml(yaml, name));
}

std::string run_size_problem(const Scenario& sc) {
  const double d = sc.duration;
  const auto over = [&](double n, double max, const std::string& what) {
    return "a run of " + figure(d) + " s " + what + " (" + figure(n) + "), at most " + figure(max) +
           " are allowed: shorten the run";
  };
  if (const double n = d / sc.sample_period; n > Limits::max_grid_points)
    return over(
        n, Limits::max_grid_points,
        "at metrics.sample_period " + seconds(sc.sample_period) + " has too many grid points");
  if (const double n = d / sc.window; n > Limits::max_windows)
    return over(n, Limits::max_windows,
                "at metrics.window " + seconds(sc.window) + " has too many utilisation windows");
  // At the nominal periods, with the FS task whatever the policy (an override may change it).
  double rate = 1.0 / sc.scheduler.period;
  for (const auto& t : sc.tasks) rate += 1.0 / t.period;
  if (const double n = d * rate; n > Limits::max_jobs)
    return over(n, Limits::max_jobs, "at the nominal task periods releases too many jobs") +
           " or lengthen the periods";
  return {};
}

void apply(Scenario& sc, const RunOverrides& o) {
  if (o.policy_plugin) {
    sc.scheduler.policy_plugin = *o.policy_plugin;
    sc.scheduler.policy.name.clear();
  }
  if (o.policy) sc.scheduler.policy.name = *o.policy;
  if (o.noise) sc.utilisation_noise = *o.noise;
  if (o.seed) sc.seed = *o.seed;
  if (o.duration) {
    const auto bad = [&](const std::string& why) {
      throw ConfigError(sc.source.string(), 0, 0, "duration",
                        "overridden to " + figure(*o.duration) + " s: " + why);
    };
    if (!(*o.duration > 0.0 && *o.duration <= Limits::max_duration))
      bad("must be in (0, " + figure(Limits::max_duration) + "] seconds");
    sc.duration = *o.duration;
    if (const std::string why = run_size_problem(sc); !why.empty()) bad(why);
  }
}

Scenario load_scenario(const std::filesystem::path& file) {
  Scenario sc = Parser(file.parent_path()).scenario(load_yaml(file, "scenario file"));
  sc.source = file;
  return sc;
}

}  // namespace fbsched::config
