#include "fbsched/config/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <set>
#include <sstream>

namespace fbsched::config {

ConfigError::ConfigError(std::string file, int line, int column, std::string key,
                         std::string message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : "") +
                         (column > 0 ? ":" + std::to_string(column) : "") + ": " +
                         (key.empty() ? "" : key + ": ") + message),
      file_(std::move(file)),
      key_(std::move(key)),
      line_(line) {}

namespace {

// A node together with its dotted key path, for messages.
struct At {
  YAML::Node node;
  std::string key;
};

class Parser {
 public:
  Parser(std::string file, std::filesystem::path base)
      : file_(std::move(file)), base_(std::move(base)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key,
                         const std::string& msg) const {
    const YAML::Mark m = n.IsDefined() ? n.Mark() : YAML::Mark::null_mark();
    const bool known = m.line >= 0 && !(m.line == -1);
    throw ConfigError(file_, known ? m.line + 1 : 0, known ? m.column + 1 : 0, key, msg);
  }

  void expect_map(const At& a, std::initializer_list<const char*> allowed) const {
    if (!a.node.IsMap()) fail(a.node, a.key, "expected a mapping");
    for (const auto& kv : a.node) {
      const auto name = kv.first.as<std::string>();
      bool ok = false;
      for (const char* k : allowed) ok = ok || name == k;
      if (!ok) {
        std::string list;
        for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
        fail(kv.first, join(a.key, name), "unknown key (allowed: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

  [[nodiscard]] At child(const At& a, const char* name) const {
    return {a.node[name], join(a.key, name)};
  }
  [[nodiscard]] At item(const At& a, std::size_t i) const {
    return {a.node[i], a.key + "[" + std::to_string(i) + "]"};
  }

  [[nodiscard]] double number(const At& a) const {
    if (!a.node.IsScalar()) fail(a.node, a.key, "expected a number");
    double v = 0.0;
    try {
      v = a.node.as<double>();
    } catch (const YAML::Exception&) {
      fail(a.node, a.key, "expected a number, got '" + a.node.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(a.node, a.key, "must be finite, got '" + a.node.Scalar() + "'");
    return v;
  }

  double number(const At& parent, const char* name, double fallback,
                const std::function<bool(double)>& ok = {}, const char* rule = "") const {
    const At a = child(parent, name);
    if (!a.node.IsDefined() || a.node.IsNull()) return check(a, fallback, ok, rule);
    return check(a, number(a), ok, rule);
  }

  double required_number(const At& parent, const char* name,
                         const std::function<bool(double)>& ok = {}, const char* rule = "") const {
    const At a = child(parent, name);
    if (!a.node.IsDefined()) fail(parent.node, a.key, "required key is missing");
    return check(a, number(a), ok, rule);
  }

  double check(const At& a, double v, const std::function<bool(double)>& ok,
               const char* rule) const {
    if (ok && !ok(v)) {
      std::ostringstream os;
      os << rule << ", got " << v;
      fail(a.node, a.key, os.str());
    }
    return v;
  }

  [[nodiscard]] std::int64_t integer(const At& a) const {
    if (!a.node.IsScalar()) fail(a.node, a.key, "expected an integer");
    try {
      return a.node.as<std::int64_t>();
    } catch (const YAML::Exception&) {
      fail(a.node, a.key, "expected an integer, got '" + a.node.Scalar() + "'");
    }
  }

  [[nodiscard]] std::string text(const At& a) const {
    if (!a.node.IsScalar()) fail(a.node, a.key, "expected a string");
    return a.node.Scalar();
  }

  std::string text(const At& parent, const char* name, std::string fallback) const {
    const At a = child(parent, name);
    if (!a.node.IsDefined() || a.node.IsNull()) return fallback;
    return text(a);
  }

  [[nodiscard]] std::vector<double> numbers(const At& a) const {
    if (!a.node.IsSequence()) fail(a.node, a.key, "expected a list of numbers");
    std::vector<double> v;
    for (std::size_t i = 0; i < a.node.size(); ++i) v.push_back(number(item(a, i)));
    return v;
  }

  [[nodiscard]] std::filesystem::path path(const std::string& p) const {
    const std::filesystem::path fp(p);
    return fp.is_relative() && !base_.empty() ? base_ / fp : fp;
  }

  core::StateSpace plant(const At& a) const {
    expect_map(a, {"transfer_function", "state_space"});
    const At tf = child(a, "transfer_function");
    const At ss = child(a, "state_space");
    if (tf.node.IsDefined() == ss.node.IsDefined())
      fail(a.node, a.key, "give exactly one of transfer_function or state_space");
    try {
      if (tf.node.IsDefined()) {
        expect_map(tf, {"num", "den"});
        const At num = child(tf, "num"), den = child(tf, "den");
        if (!num.node.IsDefined()) fail(tf.node, num.key, "required key is missing");
        if (!den.node.IsDefined()) fail(tf.node, den.key, "required key is missing");
        return core::from_transfer_function(numbers(num), numbers(den));
      }
      expect_map(ss, {"A", "B", "C", "D"});
      core::StateSpace m;
      m.A = matrix(child(ss, "A"));
      m.B = matrix(child(ss, "B"));
      m.C = matrix(child(ss, "C"));
      const At d = child(ss, "D");
      m.D = d.node.IsDefined() ? matrix(d) : Eigen::MatrixXd::Zero(m.C.rows(), m.B.cols());
      core::validate(m);
      return m;
    } catch (const core::ModelError& e) {
      fail(a.node, a.key, e.what());
    }
  }

  Eigen::MatrixXd matrix(const At& a) const {
    if (!a.node.IsDefined()) fail(a.node, a.key, "required key is missing");
    if (!a.node.IsSequence() || a.node.size() == 0) fail(a.node, a.key, "expected a list of rows");
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < a.node.size(); ++i) rows.push_back(numbers(item(a, i)));
    Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(rows[0].size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].size() != rows[0].size()) fail(a.node[i], a.key, "rows have different lengths");
      for (std::size_t j = 0; j < rows[i].size(); ++j)
        m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
    return m;
  }

  core::PidParams pid(const At& a, core::PidParams p) const {
    expect_map(a, {"K", "Ti", "Td", "beta", "N", "derivative"});
    p.K = number(a, "K", p.K);
    p.Ti = number(
        a, "Ti", p.Ti, [](double v) { return v >= 0.0; }, "must be >= 0 (0 disables)");
    p.Td = number(
        a, "Td", p.Td, [](double v) { return v >= 0.0; }, "must be >= 0 (0 disables)");
    p.beta = number(a, "beta", p.beta);
    p.N = number(
        a, "N", p.N, [](double v) { return v > 0.0; }, "must be > 0");
    const At d = child(a, "derivative");
    if (d.node.IsDefined()) {
      const std::string s = text(d);
      if (s == "measurement")
        p.derivative = core::DerivativeOn::Measurement;
      else if (s == "error")
        p.derivative = core::DerivativeOn::Error;
      else
        fail(d.node, d.key, "must be 'measurement' or 'error', got '" + s + "'");
    }
    return p;
  }

  core::ExecProfile exec(const At& a, double variance) const {
    expect_map(a, {"times", "mean"});
    const At times = child(a, "times"), mean = child(a, "mean");
    if (!mean.node.IsDefined()) fail(a.node, mean.key, "required key is missing");
    const std::vector<double> m = numbers(mean);
    std::vector<double> t = times.node.IsDefined() ? numbers(times) : std::vector<double>{0.0};
    if (t.size() != m.size())
      fail(a.node, a.key,
           "times and mean must have the same length (" + std::to_string(t.size()) + " vs " +
               std::to_string(m.size()) + ")");
    if (t.empty() || t[0] != 0.0) fail(times.node, times.key, "must start at 0");
    core::ExecProfile p;
    p.noise_variance = variance;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (i > 0 && !(t[i] > t[i - 1]))
        fail(times.node[i], times.key, "times must increase strictly");
      if (!(m[i] >= 0.0)) fail(mean.node[i], mean.key, "execution times must be >= 0");
      p.segments.push_back({t[i], m[i]});
    }
    return p;
  }

  TargetSpec target(const At& a, std::size_t dims) const {
    expect_map(a, {"arc", "waypoints", "sine"});
    if (a.node.size() != 1) fail(a.node, a.key, "give exactly one of arc, waypoints or sine");
    if (const At arc = child(a, "arc"); arc.node.IsDefined()) {
      expect_map(arc, {"centre", "radius", "start_angle", "end_angle", "start_time", "duration"});
      core::ArcSpec s;
      const At c = child(arc, "centre");
      if (c.node.IsDefined()) {
        const auto v = numbers(c);
        if (v.size() != 2) fail(c.node, c.key, "expected [x, y]");
        s.cx = v[0];
        s.cy = v[1];
      }
      constexpr double deg = std::numbers::pi / 180.0;
      s.radius = number(
          arc, "radius", s.radius, [](double v) { return v > 0.0; }, "must be > 0");
      s.start_angle = number(arc, "start_angle", 180.0) * deg;
      s.end_angle = number(arc, "end_angle", 0.0) * deg;
      s.t0 = number(arc, "start_time", 0.0);
      s.duration = number(
          arc, "duration", s.duration, [](double v) { return v > 0.0; }, "must be > 0");
      if (dims != 2)
        fail(arc.node, arc.key,
             "an arc has 2 coordinates but there are " + std::to_string(dims) + " loops");
      return s;
    }
    if (const At w = child(a, "waypoints"); w.node.IsDefined()) {
      if (!w.node.IsSequence() || w.node.size() == 0)
        fail(w.node, w.key, "expected a list of {t, p}");
      std::vector<core::Waypoint> pts;
      for (std::size_t i = 0; i < w.node.size(); ++i) {
        const At it = item(w, i);
        expect_map(it, {"t", "p"});
        core::Waypoint p{required_number(it, "t"), numbers(child(it, "p"))};
        if (p.p.size() != dims)
          fail(it.node, it.key,
               "point has " + std::to_string(p.p.size()) + " coordinates, expected " +
                   std::to_string(dims));
        if (!pts.empty() && !(p.t > pts.back().t))
          fail(it.node, it.key + ".t", "times must increase strictly");
        pts.push_back(std::move(p));
      }
      return pts;
    }
    const At s = child(a, "sine");
    if (!s.node.IsSequence() || s.node.size() != dims)
      fail(s.node, s.key,
           "expected a list with one {offset, amplitude, frequency, phase} per loop");
    std::vector<core::SineAxis> axes;
    for (std::size_t i = 0; i < s.node.size(); ++i) {
      const At it = item(s, i);
      expect_map(it, {"offset", "amplitude", "frequency", "phase"});
      axes.push_back({number(it, "offset", 0.0), number(it, "amplitude", 0.0),
                      number(
                          it, "frequency", 0.0, [](double v) { return v >= 0.0; }, "must be >= 0"),
                      number(it, "phase", 0.0)});
    }
    return axes;
  }

  Scenario scenario(const YAML::Node& root) const {
    const At top{root, ""};
    if (!root.IsDefined() || root.IsNull()) fail(root, "", "file is empty");
    expect_map(top, {"name", "duration", "seed", "scheduling", "noise", "exec_noise_variance",
                     "metrics", "plant", "loops", "pid", "target", "tasks", "scheduler", "sweep"});
    Scenario sc;
    sc.name = text(top, "name", sc.name);
    sc.duration = number(
        top, "duration", sc.duration, [](double v) { return v > 0.0 && v <= 1e6; },
        "must be in (0, 1e6] seconds");
    if (const At s = child(top, "seed"); s.node.IsDefined()) {
      const auto v = integer(s);
      if (v < 0) fail(s.node, s.key, "must be >= 0");
      sc.seed = static_cast<std::uint64_t>(v);
    }
    const std::string sched = text(top, "scheduling", "fixed-priority");
    if (sched == "fixed-priority")
      sc.scheduling = kernel::Scheduling::FixedPriority;
    else if (sched == "edf")
      sc.scheduling = kernel::Scheduling::Edf;
    else
      fail(root["scheduling"], "scheduling",
           "must be 'fixed-priority' or 'edf', got '" + sched + "'");
    sc.utilisation_noise = number(
        top, "noise", 0.0, [](double v) { return v >= 0.0 && v <= 1.0; },
        "utilisation noise r must be in [0, 1]");
    const double variance = number(
        top, "exec_noise_variance", 0.01, [](double v) { return v >= 0.0 && v < 1.0; },
        "must be in [0, 1)");

    if (const At m = child(top, "metrics"); m.node.IsDefined()) {
      expect_map(m, {"sample_period", "window"});
      sc.sample_period = number(
          m, "sample_period", sc.sample_period, [](double v) { return v > 0.0; }, "must be > 0");
      sc.window = number(
          m, "window", sc.window,
          [](double v) {
            const double k = std::round(1.0 / v);
            return v > 0.0 && v <= 1.0 && std::abs(k * v - 1.0) < 1e-9;
          },
          "must divide 1 s");
    }
    if (sc.sample_period > sc.duration)
      fail(root["metrics"], "metrics.sample_period", "exceeds the duration");

    // Plant: a default model, then one entry per loop that may override it.
    std::optional<core::StateSpace> default_plant;
    if (const At p = child(top, "plant"); p.node.IsDefined()) default_plant = plant(p);
    const At loops = child(top, "loops");
    if (!loops.node.IsDefined()) fail(root, "loops", "required key is missing");
    if (!loops.node.IsSequence() || loops.node.size() == 0)
      fail(loops.node, loops.key, "expected a non-empty list");
    std::set<std::string> loop_names;
    for (std::size_t i = 0; i < loops.node.size(); ++i) {
      const At l = item(loops, i);
      expect_map(l, {"name", "transfer_function", "state_space", "initial_state"});
      LoopSpec ls;
      ls.name = text(l, "name", "loop" + std::to_string(i));
      if (!loop_names.insert(ls.name).second)
        fail(l.node, l.key + ".name", "duplicate loop name '" + ls.name + "'");
      if (l.node["transfer_function"] || l.node["state_space"]) {
        YAML::Node m;
        if (l.node["transfer_function"]) m["transfer_function"] = l.node["transfer_function"];
        if (l.node["state_space"]) m["state_space"] = l.node["state_space"];
        ls.plant = plant({m, l.key});
      } else if (default_plant) {
        ls.plant = *default_plant;
      } else {
        fail(l.node, l.key,
             "no plant: give transfer_function/state_space here or a top-level plant");
      }
      if (const At x0 = child(l, "initial_state"); x0.node.IsDefined()) {
        ls.initial_state = numbers(x0);
        if (static_cast<Eigen::Index>(ls.initial_state.size()) != ls.plant.states())
          fail(x0.node, x0.key, "expected " + std::to_string(ls.plant.states()) + " entries");
      }
      sc.loops.push_back(std::move(ls));
    }

    core::PidParams default_pid;
    if (const At p = child(top, "pid"); p.node.IsDefined()) default_pid = pid(p, default_pid);

    const At tasks = child(top, "tasks");
    if (!tasks.node.IsDefined()) fail(root, "tasks", "required key is missing");
    if (!tasks.node.IsSequence() || tasks.node.size() == 0)
      fail(tasks.node, tasks.key, "expected a non-empty list");
    std::set<std::string> task_names;
    std::vector<bool> loop_used(sc.loops.size(), false);
    for (std::size_t i = 0; i < tasks.node.size(); ++i) {
      const At t = item(tasks, i);
      expect_map(t, {"name", "kind", "loop", "period", "h_max", "priority", "exec_time", "pid"});
      TaskSpec ts;
      ts.name = text(t, "name", "task" + std::to_string(i + 1));
      if (!task_names.insert(ts.name).second)
        fail(t.node, t.key + ".name", "duplicate task name '" + ts.name + "'");
      const std::string kind = text(t, "kind", "other");
      if (kind == "control")
        ts.kind = TaskKind::Control;
      else if (kind != "other")
        fail(t.node["kind"], t.key + ".kind", "must be 'control' or 'other', got '" + kind + "'");
      ts.period = required_number(
          t, "period", [](double v) { return v > 0.0 && v <= 1e3; },
          "period must be > 0 (and at most 1000 s)");
      const auto prio = child(t, "priority");
      ts.priority =
          prio.node.IsDefined() ? static_cast<int>(integer(prio)) : static_cast<int>(i + 1);
      const At ex = child(t, "exec_time");
      if (!ex.node.IsDefined()) fail(t.node, ex.key, "required key is missing");
      ts.exec = exec(ex, variance);
      if (ts.kind == TaskKind::Control) {
        const At l = child(t, "loop");
        if (!l.node.IsDefined()) fail(t.node, l.key, "a control task needs a loop");
        const std::string ln = text(l);
        std::size_t idx = sc.loops.size();
        for (std::size_t k = 0; k < sc.loops.size(); ++k)
          if (sc.loops[k].name == ln) idx = k;
        if (idx == sc.loops.size()) fail(l.node, l.key, "no loop named '" + ln + "'");
        if (loop_used[idx]) fail(l.node, l.key, "loop '" + ln + "' already has a control task");
        loop_used[idx] = true;
        ts.loop = idx;
        ts.h_max = number(
            t, "h_max", ts.period, [&](double v) { return v >= ts.period; },
            "h_max must be >= the nominal period");
        ts.pid = default_pid;
        if (const At p = child(t, "pid"); p.node.IsDefined()) ts.pid = pid(p, default_pid);
      } else {
        for (const char* k : {"loop", "h_max", "pid"})
          if (t.node[k]) fail(t.node[k], t.key + "." + k, "only control tasks take this key");
      }
      sc.tasks.push_back(std::move(ts));
    }
    for (std::size_t k = 0; k < sc.loops.size(); ++k)
      if (!loop_used[k])
        fail(loops.node[k], loops.key + "[" + std::to_string(k) + "]", "loop has no control task");

    const At target_node = child(top, "target");
    if (!target_node.node.IsDefined()) fail(root, "target", "required key is missing");
    sc.target = target(target_node, sc.loops.size());

    const At s = child(top, "scheduler");
    if (s.node.IsDefined()) {
      expect_map(
          s, {"policy", "u_ref", "period", "exec_time", "priority", "table", "design", "gains"});
      auto& p = sc.scheduler.policy;
      p.name = text(s, "policy", p.name);
      if (s.node["policy"]) sc.scheduler.policy_line = s.node["policy"].Mark().line + 1;
      p.u_ref = number(
          s, "u_ref", p.u_ref, [](double v) { return v > 0.0 && v <= 1.0; },
          "U_R must lie in (0, 1]");
      sc.scheduler.period = number(
          s, "period", sc.scheduler.period, [](double v) { return v > 0.0; }, "must be > 0");
      sc.scheduler.exec_time = number(
          s, "exec_time", sc.scheduler.exec_time,
          [&](double v) { return v >= 0.0 && v < sc.scheduler.period; },
          "must be >= 0 and below the scheduler period");
      if (const At pr = child(s, "priority"); pr.node.IsDefined())
        sc.scheduler.priority = static_cast<int>(integer(pr));
      const std::string table = text(s, "table", "paper");
      p.table = table == "paper" ? table : path(table).string();
      const std::string design = text(s, "design", "");
      p.design = design.empty() ? design : path(design).string();
      if (const At g = child(s, "gains"); g.node.IsDefined()) {
        expect_map(g, {"ge", "gec", "grf"});
        const auto pos = [](double v) { return v > 0.0; };
        p.ge = number(g, "ge", p.ge, pos, "must be > 0");
        p.gec = number(g, "gec", p.gec, pos, "must be > 0");
        p.grf = number(g, "grf", p.grf, pos, "must be > 0");
      }
    }
    for (std::size_t i : sc.control_tasks()) sc.scheduler.policy.h_max.push_back(sc.tasks[i].h_max);

    if (const At sw = child(top, "sweep"); sw.node.IsDefined()) {
      expect_map(sw, {"policies", "noise", "seeds"});
      if (const At ps = child(sw, "policies"); ps.node.IsDefined()) {
        if (!ps.node.IsSequence()) fail(ps.node, ps.key, "expected a list of policy names");
        sc.sweep.policies.clear();
        for (std::size_t i = 0; i < ps.node.size(); ++i)
          sc.sweep.policies.push_back(text(item(ps, i)));
      }
      if (const At n = child(sw, "noise"); n.node.IsDefined()) {
        sc.sweep.noise = numbers(n);
        for (std::size_t i = 0; i < sc.sweep.noise.size(); ++i)
          if (!(sc.sweep.noise[i] >= 0.0 && sc.sweep.noise[i] <= 1.0))
            fail(n.node[i], n.key, "noise r must be in [0, 1]");
      }
      if (const At n = child(sw, "seeds"); n.node.IsDefined()) {
        const auto v = integer(n);
        if (v < 1 || v > 100000) fail(n.node, n.key, "must be in 1..100000");
        sc.sweep.seeds = static_cast<int>(v);
      }
    }
    return sc;
  }

 private:
  std::string file_;
  std::filesystem::path base_;
};

}  // namespace

std::vector<std::size_t> Scenario::control_tasks() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (tasks[i].kind == TaskKind::Control) out.push_back(i);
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
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name, e.mark.line + 1, e.mark.column + 1, "", "malformed YAML: " + e.msg);
  }
  Parser p(name, base_dir);
  try {
    Scenario sc = p.scenario(root);
    return sc;
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, e.mark.line + 1, e.mark.column + 1, "", e.msg);
  }
}

Scenario load_scenario(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    throw ConfigError(file.string(), 0, 0, "",
                      "cannot open scenario file (no such file or unreadable)");
  std::stringstream ss;
  ss << in.rdbuf();
  Scenario sc = parse_scenario(ss.str(), file.string(), file.parent_path());
  sc.source = file;
  return sc;
}

}  // namespace fbsched::config
