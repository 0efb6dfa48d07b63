#include "fbsched/launch/deployment.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

namespace fbsched::launch {

const std::vector<std::string>& known_vendors() {
  static const std::vector<std::string> v{"fastdds", "cyclonedds"};
  return v;
}

namespace {

namespace fs = std::filesystem;

// A node together with its dotted key path, for messages.
struct At {
  YAML::Node node;
  std::string key;
};

// Ids DDS accepts with the default port mapping (both vendors).
constexpr int kMaxDomain = 232;

bool is_word(const std::string& s) {
  if (s.empty() || s.front() == '.' || s.front() == '-') return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

bool is_env_name(const std::string& s) {
  if (s.empty() || (s.front() >= '0' && s.front() <= '9')) return false;
  for (const char c : s) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

bool is_executable_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

std::string join_list(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

fs::path absolute_normal(const fs::path& p) {
  return fs::absolute(p).lexically_normal();
}

class Parser {
 public:
  Parser(std::string file, fs::path base, fs::path bin, const Overrides& o)
      : file_(std::move(file)), bin_(std::move(bin)), over_(o) {
    d_.deployment_dir = absolute_normal(base);
  }

  Deployment parse(const YAML::Node& root) {
    const At top{root, ""};
    if (!root.IsDefined() || root.IsNull())
      fail(root, "", "empty deployment (expected a mapping with 'processes')");
    expect_map(top,
               {"name", "vars", "vendor", "domain", "scenario", "out", "summary", "timeout", "processes"});
    d_.source = file_;
    has_scenario_ = static_cast<bool>(root["scenario"]);

    // Variables become available in this order, so each field may use the ones before it.
    if (const At a = child(top, "name"); a.node) {
      d_.name = scalar(a);
      if (!is_word(d_.name))
        fail(a.node, a.key,
             "'" + d_.name + "' is not a valid name (letters, digits, '_', '-', '.')");
    } else {
      d_.name = fs::path(file_).stem().string();
    }
    vars_["name"] = d_.name;
    vars_["deployment_dir"] = d_.deployment_dir.string();

    // User variables with defaults, e.g. the policy; --set NAME=VALUE replaces one.
    std::set<std::string> declared;
    if (const At a = child(top, "vars"); a.node) {
      if (!a.node.IsMap()) fail(a.node, a.key, "expected a mapping of NAME: value");
      for (const auto& kv : a.node) {
        const std::string k = kv.first.as<std::string>();
        const At v{kv.second, join(a.key, k)};
        if (!is_word(k)) fail(kv.first, v.key, "'" + k + "' is not a valid variable name");
        if (vars_.count(k) || k == "domain" || k == "scenario" || k == "out")
          fail(kv.first, v.key, "'" + k + "' is a built-in variable");
        vars_[k] = subst(v, scalar(v));
        declared.insert(k);
      }
    }
    for (const auto& [k, v] : over_.vars) {
      if (!declared.count(k))
        throw ConfigError(file_, 0, 0, "vars",
                          "--set " + k + ": the deployment declares no variable '" + k + "' under vars:");
      vars_[k] = v;
    }

    if (const At a = child(top, "vendor"); a.node) d_.vendor = vendor(a);
    if (const At a = child(top, "domain"); a.node) d_.domain = domain(a);
    if (over_.domain) d_.domain = *over_.domain;
    vars_["domain"] = std::to_string(d_.domain);

    if (const At a = child(top, "scenario"); a.node) {
      d_.scenario = absolute_normal(d_.deployment_dir / subst(a, scalar(a)));
      std::error_code ec;
      if (!fs::is_regular_file(d_.scenario, ec))
        fail(a.node, a.key, "scenario file " + d_.scenario.string() + " not found");
      vars_["scenario"] = d_.scenario.string();
    }

    {
      const At a = child(top, "out");
      // The file's value is still checked when --out replaces it, so a bad file fails everywhere.
      const fs::path from_file =
          a.node ? fs::path(subst(a, scalar(a))) : fs::path("results") / d_.name;
      if (a.node && from_file.empty()) fail(a.node, a.key, "must not be empty");
      d_.out = absolute_normal(over_.out ? *over_.out : from_file);
      vars_["out"] = d_.out.string();
    }

    if (const At a = child(top, "summary"); a.node) {
      const std::string s = subst(a, scalar(a));
      if (s.empty()) fail(a.node, a.key, "must not be empty");
      d_.summary = absolute_normal(s);
    }

    if (const At a = child(top, "timeout"); a.node) {
      const double t = number(a);
      if (!(t > 0.0)) fail(a.node, a.key, "must be > 0 seconds");
      d_.timeout = t;
    }
    if (over_.timeout) d_.timeout = *over_.timeout;

    const At procs = child(top, "processes");
    if (!procs.node) fail(root, "processes", "missing key (a list of processes to start)");
    if (!procs.node.IsSequence()) fail(procs.node, procs.key, "expected a list of processes");
    if (procs.node.size() == 0) fail(procs.node, procs.key, "must list at least one process");
    std::set<std::string> names;
    for (std::size_t i = 0; i < procs.node.size(); ++i) {
      const At p{procs.node[i], procs.key + "[" + std::to_string(i) + "]"};
      ProcessSpec spec = process(p);
      if (!names.insert(spec.name).second) {
        const At n = child(p, "name");
        fail(n.node, n.key, "duplicate process name '" + spec.name + "'");
      }
      d_.processes.push_back(std::move(spec));
    }
    return std::move(d_);
  }

 private:
  ProcessSpec process(const At& p) {
    expect_map(p, {"name", "component", "command", "args", "vendor", "env", "until", "start_delay",
                   "fbsched_args"});
    ProcessSpec s;
    s.line = p.node.Mark().line + 1;

    const At name = child(p, "name");
    if (!name.node) fail(p.node, name.key, "missing key");
    s.name = scalar(name);
    if (!is_word(s.name))
      fail(name.node, name.key,
           "'" + s.name + "' is not a valid process name (letters, digits, '_', '-', '.')");

    const At comp = child(p, "component");
    const At cmd = child(p, "command");
    if (comp.node && cmd.node)
      fail(cmd.node, cmd.key, "give either 'component' or 'command', not both");
    if (!comp.node && !cmd.node) fail(p.node, p.key, "missing key 'component' (or 'command')");
    if (comp.node) {
      s.component = scalar(comp);
      if (!is_word(s.component))
        fail(comp.node, comp.key, "'" + s.component + "' is not a valid component name");
      const fs::path exe = bin_ / ("fbsched-" + s.component);
      if (!is_executable_file(exe))
        fail(comp.node, comp.key,
             "component '" + s.component + "': executable " + exe.string() + " not found");
      s.executable = exe.string();
      s.fbsched_args = true;
    } else {
      const std::vector<std::string> words = list(cmd);
      if (words.empty()) fail(cmd.node, cmd.key, "must name the program to run");
      s.executable = resolve_command(At{cmd.node[0], cmd.key + "[0]"}, words.front());
      s.args.assign(words.begin() + 1, words.end());
      s.fbsched_args = false;
    }

    if (const At a = child(p, "args"); a.node) {
      const auto more = list(a);
      s.args.insert(s.args.end(), more.begin(), more.end());
    }

    s.vendor = d_.vendor;
    if (const At a = child(p, "vendor"); a.node) s.vendor = vendor(a);
    if (over_.vendor) s.vendor = *over_.vendor;

    if (const At a = child(p, "env"); a.node) {
      if (!a.node.IsMap()) fail(a.node, a.key, "expected a mapping of NAME: value");
      check_unique_keys(a);
      for (const auto& kv : a.node) {
        const At k{kv.first, a.key + "." + kv.first.as<std::string>()};
        const std::string var = kv.first.as<std::string>();
        if (!is_env_name(var))
          fail(kv.first, k.key, "'" + var + "' is not a valid environment variable name");
        s.env[var] = subst(At{kv.second, k.key}, scalar(At{kv.second, k.key}));
      }
    }

    if (const At a = child(p, "until"); a.node) {
      const std::string u = scalar(a);
      if (u == "exit") {
        s.until = Until::Exit;
      } else if (u == "stop") {
        s.until = Until::Stop;
      } else {
        fail(a.node, a.key, "'" + u + "' is not one of: exit, stop");
      }
    }

    if (const At a = child(p, "start_delay"); a.node) {
      s.start_delay = number(a);
      if (!(s.start_delay >= 0.0)) fail(a.node, a.key, "must be >= 0 seconds");
    }

    if (const At a = child(p, "fbsched_args"); a.node) {
      if (!a.node.IsScalar()) fail(a.node, a.key, "expected true or false");
      bool b = false;
      if (!YAML::convert<bool>::decode(a.node, b)) fail(a.node, a.key, "expected true or false");
      s.fbsched_args = b;
    }
    return s;
  }

  std::string resolve_command(const At& a, const std::string& word) const {
    if (word.find('/') != std::string::npos) {
      const fs::path exe = absolute_normal(d_.deployment_dir / word);
      if (!is_executable_file(exe))
        fail(a.node, a.key, "command " + exe.string() + " not found or not executable");
      return exe.string();
    }
    // A bare name is looked up on PATH now, so a typo fails before anything starts.
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path ? path : "/usr/bin:/bin");
    for (std::string dir; std::getline(dirs, dir, ':');) {
      if (!dir.empty() && is_executable_file(fs::path(dir) / word)) return word;
    }
    fail(a.node, a.key, "command '" + word + "' not found on PATH");
  }

  std::string vendor(const At& a) const {
    const std::string v = scalar(a);
    for (const auto& k : known_vendors())
      if (k == v) return v;
    fail(a.node, a.key,
         "unknown vendor '" + v + "' (available: " + join_list(known_vendors()) + ")");
  }

  int domain(const At& a) const {
    int v = 0;
    if (!a.node.IsScalar() || !YAML::convert<int>::decode(a.node, v))
      fail(a.node, a.key, "expected an integer");
    if (v < 0 || v > kMaxDomain)
      fail(a.node, a.key, "must lie in 0.." + std::to_string(kMaxDomain));
    return v;
  }

  double number(const At& a) const {
    double v = 0.0;
    if (!a.node.IsScalar() || !YAML::convert<double>::decode(a.node, v) || !std::isfinite(v))
      fail(a.node, a.key, "expected a number");
    return v;
  }

  std::string scalar(const At& a) const {
    if (!a.node.IsScalar()) fail(a.node, a.key, "expected a string");
    return a.node.as<std::string>();
  }

  std::vector<std::string> list(const At& a) const {
    if (!a.node.IsSequence()) fail(a.node, a.key, "expected a list of strings");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < a.node.size(); ++i) {
      const At e{a.node[i], a.key + "[" + std::to_string(i) + "]"};
      out.push_back(subst(e, scalar(e)));
    }
    return out;
  }

  // ${var} -> value; $${ -> literal ${. Unknown or not-yet-defined variables are errors.
  std::string subst(const At& a, const std::string& s) const {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.compare(i, 3, "$${") == 0) {
        out += "${";
        i += 2;
        continue;
      }
      if (s.compare(i, 2, "${") != 0) {
        out += s[i];
        continue;
      }
      const std::size_t end = s.find('}', i + 2);
      if (end == std::string::npos) fail(a.node, a.key, "unterminated '${' in '" + s + "'");
      const std::string var = s.substr(i + 2, end - i - 2);
      const auto it = vars_.find(var);
      if (it == vars_.end()) {
        static const std::set<std::string> all{"name", "deployment_dir", "domain", "scenario",
                                               "out"};
        if (var == "scenario" && !has_scenario_)
          fail(a.node, a.key, "${scenario} is used but the deployment names no 'scenario'");
        if (all.count(var))
          fail(a.node, a.key,
               "${" + var + "} is not available here (it is defined after this key)");
        fail(a.node, a.key,
             "unknown variable ${" + var +
                 "} (known: ${name}, ${deployment_dir}, ${domain}, ${scenario}, ${out} and those under vars:)");
      }
      out += it->second;
      i = end;
    }
    return out;
  }

  void check_unique_keys(const At& a) const {
    std::set<std::string> seen;
    for (const auto& kv : a.node) {
      const std::string k = kv.first.as<std::string>();
      if (!seen.insert(k).second) fail(kv.first, join(a.key, k), "duplicate key");
    }
  }

  void expect_map(const At& a, std::initializer_list<const char*> allowed) const {
    if (!a.node.IsMap()) fail(a.node, a.key, "expected a mapping");
    check_unique_keys(a);
    for (const auto& kv : a.node) {
      const auto name = kv.first.as<std::string>();
      bool ok = false;
      for (const char* k : allowed) ok = ok || name == k;
      if (!ok) {
        std::string known;
        for (const char* k : allowed) known += (known.empty() ? "" : ", ") + std::string(k);
        fail(kv.first, join(a.key, name), "unknown key (allowed: " + known + ")");
      }
    }
  }

  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

  [[nodiscard]] static At child(const At& a, const char* name) {
    return {a.node[name], join(a.key, name)};
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key,
                         const std::string& msg) const {
    const YAML::Mark m = n.IsDefined() ? n.Mark() : YAML::Mark::null_mark();
    const bool known = m.line >= 0;
    throw ConfigError(file_, known ? m.line + 1 : 0, known ? m.column + 1 : 0, key, msg);
  }

  std::string file_;
  fs::path bin_;
  const Overrides& over_;
  Deployment d_;
  std::map<std::string, std::string> vars_;
  bool has_scenario_ = false;
};

}  // namespace

Deployment parse_deployment(const std::string& yaml, const std::string& name,
                            const fs::path& base_dir, const fs::path& bin_dir,
                            const Overrides& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name, e.mark.line + 1, e.mark.column + 1, "", "malformed YAML: " + e.msg);
  }
  try {
    return Parser(name, base_dir, bin_dir, overrides).parse(root);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, e.mark.line + 1, e.mark.column + 1, "", e.msg);
  }
}

Deployment load_deployment(const fs::path& file, const fs::path& bin_dir,
                           const Overrides& overrides) {
  std::ifstream in(file);
  if (!in)
    throw ConfigError(file.string(), 0, 0, "",
                      "cannot open deployment file (no such file or unreadable)");
  std::stringstream ss;
  ss << in.rdbuf();
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  return parse_deployment(ss.str(), file.string(), dir, bin_dir, overrides);
}

std::vector<std::string> command_line(const Deployment& d, const ProcessSpec& p) {
  std::vector<std::string> argv{p.executable};
  argv.insert(argv.end(), p.args.begin(), p.args.end());
  if (p.fbsched_args) {
    argv.insert(argv.end(),
                {"--dds-vendor", p.vendor, "--dds-domain", std::to_string(d.domain), "--id", p.name});
  }
  return argv;
}

fs::path log_file(const Deployment& d, const ProcessSpec& p) {
  return d.out / "logs" / (p.name + ".log");
}

std::string shell_quote(const std::string& w) {
  if (!w.empty() &&
      w.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@%") ==
          std::string::npos)
    return w;
  std::string q = "'";
  for (const char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace fbsched::launch
