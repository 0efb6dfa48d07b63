// SPDX-License-Identifier: Apache-2.0
#include "fbsched/launch/deployment.hpp"

#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>

#ifndef FBSCHED_LAUNCH_DEFAULT_VENDOR
#define FBSCHED_LAUNCH_DEFAULT_VENDOR "fastdds"  // a build without the DDS transport
#endif

namespace fbsched::launch {

const std::vector<std::string>& known_vendors() {
  static const std::vector<std::string> v{"fastdds", "cyclonedds"};
  return v;
}

std::string default_vendor() {
  return FBSCHED_LAUNCH_DEFAULT_VENDOR;
}

namespace {

namespace fs = std::filesystem;
using config::Node;

// Ids DDS accepts with the default port mapping (both vendors).
constexpr int kMaxDomain = 232;

// The run parameters, in the order they are read and passed on.
constexpr std::array<const char*, 5> kRunParameters{"policy", "policy_plugin", "noise", "seed",
                                                    "duration"};

// Names of deployments, processes, variables, components and policies: they
// become file names, environment values and log prefixes.
constexpr std::size_t kMaxWord = 64;

bool is_word(const std::string& s) {
  return config::is_name(s, kMaxWord);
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

bool is_run_parameter(const std::string& s) {
  return std::find(kRunParameters.begin(), kRunParameters.end(), s) != kRunParameters.end();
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

template <class T>
std::optional<T> parse_whole(const std::string& s) {
  T v{};
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

// The shortest text that reads back as the same double.
std::string number_text(double v) {
  std::array<char, 32> buf{};
  const auto [p, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), p);
}

class Parser {
 public:
  Parser(const fs::path& base, fs::path bin, const Overrides& o) : bin_(std::move(bin)), over_(o) {
    d_.deployment_dir = absolute_normal(base);
  }

  Deployment parse(const Node& top) {
    file_ = top.file();
    if (top.is_null()) top.fail("empty deployment (expected a mapping with 'processes')");
    top.expect_map({"name", "vars", "vendor", "domain", "scenario", "run", "out", "summary",
                    "timeout", "transport", "processes", "security", "hosts"});
    d_.source = file_;
    const Node run = top["run"];
    if (run) run.expect_map({"scenario", "policy", "policy_plugin", "noise", "seed", "duration"});
    if (run && top["scenario"])
      run["scenario"].fail("give the scenario once: under run: or at top level, not both");
    has_scenario_ = top["scenario"] || run["scenario"];

    // Variables become available in this order, so each field may use the ones before it.
    if (const Node a = top["name"]) {
      d_.name = a.text();
      if (!is_word(d_.name))
        a.fail(config::quote(d_.name) + " is not a valid name (letters, digits, '_', '-', '.'; " +
               "at most 64 bytes)");
    } else {
      d_.name = fs::path(file_).stem().string();
    }
    vars_["name"] = d_.name;
    vars_["deployment_dir"] = d_.deployment_dir.string();

    // User variables with defaults; --set NAME=VALUE replaces one.
    std::set<std::string> declared;
    if (const Node a = top["vars"]) {
      if (!a.is_map()) a.fail("expected a mapping of NAME: value");
      for (const auto& [k, key, value] : a.entries()) {
        if (!is_word(k)) key.fail(config::quote(k) + " is not a valid variable name");
        if (vars_.count(k) || k == "domain" || k == "scenario" || k == "out")
          key.fail("'" + k + "' is a built-in variable");
        if (run && is_run_parameter(k))
          key.fail(std::string("'")
                       .append(k)
                       .append("' is a run parameter: give it once, as run.")
                       .append(k));
        vars_[k] = subst(value, value.text());
        declared.insert(k);
      }
    }
    for (const auto& [k, v] : over_.vars) {
      if (run && is_run_parameter(k)) continue;  // read with the run parameters below
      if (!declared.count(k))
        throw ConfigError(file_, 0, 0, "vars",
                          std::string("--set ")
                              .append(k)
                              .append(": the deployment declares no variable '")
                              .append(k)
                              .append("' under vars:")
                              .append(is_run_parameter(k) ? " and has no run: block" : ""));
      vars_[k] = v;
    }

    // Vendor and domain as in ROS 2: flag, environment, deployment, default.
    env_vendor_ = env_vendor();
    env_domain_ = env_domain();
    if (const Node a = top["vendor"]) file_vendor_ = vendor(a);
    if (const Node a = top["domain"]) file_domain_ = static_cast<int>(domain(a));
    std::tie(d_.vendor, d_.vendor_from) = pick_vendor(env_vendor_, file_vendor_);
    std::tie(d_.domain, d_.domain_from) = pick_domain(env_domain_);
    vars_["domain"] = std::to_string(d_.domain);

    if (const Node a = run ? run["scenario"] : top["scenario"]) {
      d_.scenario = absolute_normal(d_.deployment_dir / subst(a, a.text()));
      std::error_code ec;
      if (!fs::is_regular_file(d_.scenario, ec))
        a.fail("scenario file " + d_.scenario.string() + " not found");
      vars_["scenario"] = d_.scenario.string();
    } else if (run) {
      run.fail("names no scenario (run.scenario: the scenario file)");
    }
    if (run) {
      d_.run.emplace();
      for (const char* k : kRunParameters) run_parameter(run[k], k);
    }

    {
      const Node a = top["out"];
      // The file's value is still checked when --out replaces it, so a bad file fails everywhere.
      const fs::path from_file = a ? fs::path(subst(a, a.text())) : fs::path("results") / d_.name;
      if (a && from_file.empty()) a.fail("must not be empty");
      d_.out = absolute_normal(over_.out ? *over_.out : from_file);
      vars_["out"] = d_.out.string();
    }

    if (const Node a = top["summary"]) {
      const std::string s = subst(a, a.text());
      if (s.empty()) a.fail("must not be empty");
      d_.summary = absolute_normal(s);
    }

    if (const Node a = top["timeout"]) d_.timeout = a.number(positive, "must be > 0 seconds");
    if (over_.timeout) d_.timeout = *over_.timeout;

    security(top["security"]);

    if (const Node a = top["hosts"]) hosts(a);
    const Node procs = top["processes"].require("missing key (a list of processes to start)");
    if (!procs.is_sequence()) procs.fail("expected a list of processes");
    if (procs.size() == 0) procs.fail("must list at least one process");
    std::set<std::string> names;
    for (const Node& p : procs.items()) {
      ProcessSpec spec = process(p);
      if (!names.insert(spec.name).second)
        p["name"].fail("duplicate process name '" + spec.name + "'");
      d_.processes.push_back(std::move(spec));
    }
    if (d_.security)
      for (auto& p : d_.processes)  // a process's own env: value wins (empty: no security)
        p.env.try_emplace(kSecurityEnv, (d_.security->dir / "identities" / p.name).string());
    transport(top["transport"], procs);
    if (over_.host) select_host(top);
    return std::move(d_);
  }

 private:
  static bool positive(double v) { return v > 0.0; }

  // policy, policy_plugin, noise, seed or duration: from --set, else from the file; checked here so
  // that a bad value fails before anything starts, then ${name} and passed to every component.
  void run_parameter(const Node& a, const std::string& key) {
    std::string text;
    const auto set = over_.vars.find(key);
    if (set != over_.vars.end())
      text = set->second;
    else if (a)
      text = subst(a, a.text());
    else
      return;
    const auto bad = [&](const std::string& msg) {
      if (set != over_.vars.end())
        throw ConfigError(file_, 0, 0, key, "--set " + key + "=" + text + ": " + msg);
      a.fail(msg);
    };
    RunParameters& r = *d_.run;
    if (key == "policy") {
      if (!is_word(text)) bad(config::quote(text) + " is not a valid policy name");
      r.policy = text;
    } else if (key == "policy_plugin") {
      // docs/plugins.md; relative to the deployment's directory (to the working one for --set).
      const fs::path file = set != over_.vars.end() ? absolute_normal(text)
                                                    : absolute_normal(d_.deployment_dir / text);
      std::error_code ec;
      if (text.empty() || !fs::is_regular_file(file, ec))
        bad("policy plug-in file " + file.string() + " not found");
      r.policy_plugin = file;
      text = file.string();
    } else if (key == "seed") {
      r.seed = parse_whole<std::uint64_t>(text);
      if (!r.seed) bad("expected an integer >= 0, got " + config::quote(text));
    } else {
      const auto v = parse_whole<double>(text);
      if (!v || !std::isfinite(*v)) bad("expected a number, got " + config::quote(text));
      if (key == "noise") {
        if (!(*v >= 0.0 && *v <= 1.0)) bad("utilisation noise r must be in [0, 1]");
        r.noise = v;
      } else {
        if (!(*v >= 1e-3 && *v <= config::Limits::max_duration))
          bad("must be in [0.001, " + number_text(config::Limits::max_duration) + "] seconds");
        r.duration = v;
      }
    }
    vars_[key] = text;
  }

  // security: {dir: DIR}, relative to the current directory; --security-dir replaces it.
  void security(const Node& a) {
    fs::path dir;
    if (a) {
      a.expect_map({"dir"});
      const Node dn = a["dir"].require("missing key (the directory of `fbsched security init`)");
      dir = subst(dn, dn.text());
      if (dir.empty()) dn.fail("must not be empty");
    }
    if (over_.security_dir) {
      if (over_.security_dir->empty())
        throw ConfigError(file_, 0, 0, "--security-dir", "must not be empty");
      d_.security = SecuritySpec{absolute_normal(*over_.security_dir), "--security-dir", 0};
    } else if (a) {
      d_.security = SecuritySpec{absolute_normal(dir), "deployment", a.line()};
    }
  }

  // `transport: shm` (or --transport shm): shared memory for every process, and
  // iox-roudi first when a Cyclone DDS process needs it (docs/transport.md).
  void transport(const Node& a, const Node& procs) {
    if (over_.transport) {
      if (*over_.transport != "udp" && *over_.transport != "shm")
        throw ConfigError(
            file_, 0, 0, "transport",
            "--transport: expected udp or shm, got " + config::quote(*over_.transport));
      d_.transport = *over_.transport;
    } else if (a) {
      d_.transport = a.choice<std::string>({{"udp", "udp"}, {"shm", "shm"}});
    }
    if (d_.transport != "shm") return;
    bool cyclone = false;
    for (auto& p : d_.processes) {
      if (!p.fbsched_args) continue;  // a command: the user's own business
      p.env.emplace("FBSCHED_DDS_TRANSPORT", "shm");
      if (p.env["FBSCHED_DDS_TRANSPORT"] != "shm") continue;
      cyclone = cyclone || p.vendor == "cyclonedds";
      d_.fastdds_shm = d_.fastdds_shm || p.vendor == "fastdds";
    }
    if (!cyclone) return;
    const Node& at = a ? a : procs;
    for (const auto& p : d_.processes)
      if (p.name == kRoudiName)
        at.fail(std::string("shared memory with Cyclone DDS runs iox-roudi as process '") +
                kRoudiName + "': rename the process of that name");
    ProcessSpec r;
    r.name = kRoudiName;
    r.executable = resolve_roudi(at);
    r.args = {"--log-level", "warning"};
    r.fbsched_args = r.run_args = false;
    r.until = Until::stop;
    r.ready_line = "RouDi is ready for clients";
    r.stop_last = true;
    r.line = at.line();
    d_.roudi = true;
    d_.processes.insert(d_.processes.begin(), std::move(r));
  }

  static std::string resolve_roudi(const Node& at) {
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path ? path : "/usr/bin:/bin");
    for (std::string dir; std::getline(dirs, dir, ':');)
      if (!dir.empty() && is_executable_file(fs::path(dir) / "iox-roudi")) return "iox-roudi";
    at.fail("shared memory with Cyclone DDS needs iox-roudi on PATH (Debian package iceoryx)");
  }

  ProcessSpec process(const Node& p) {
    p.expect_map({"name", "component", "command", "args", "vendor", "env", "until", "start_delay",
                  "fbsched_args", "run_args", "host", "restart", "restart_limit", "restart_backoff",
                  "required"});
    ProcessSpec s;
    s.line = p.line();

    const Node name = p["name"].require("missing key");
    s.name = name.text();
    if (!is_word(s.name))
      name.fail(config::quote(s.name) +
                " is not a valid process name (letters, digits, '_', '-', '.'; at most 64 bytes)");

    const Node comp = p["component"];
    const Node cmd = p["command"];
    if (comp && cmd) cmd.fail("give either 'component' or 'command', not both");
    if (!comp && !cmd) p.fail("missing key 'component' (or 'command')");
    if (comp) {
      s.component = comp.text();
      if (!is_word(s.component))
        comp.fail(config::quote(s.component) + " is not a valid component name");
      const fs::path exe = bin_ / ("fbsched-" + s.component);
      if (!is_executable_file(exe))
        comp.fail("component '" + s.component + "': executable " + exe.string() + " not found");
      s.executable = exe.string();
      s.fbsched_args = true;
    } else {
      const std::vector<std::string> words = list(cmd);
      if (words.empty()) cmd.fail("must name the program to run");
      s.executable = resolve_command(cmd[0], words.front());
      s.args.assign(words.begin() + 1, words.end());
      s.fbsched_args = false;
    }

    if (const Node a = p["args"]) {
      const auto more = list(a);
      s.args.insert(s.args.end(), more.begin(), more.end());
    }

    std::optional<std::string> own_env_vendor = env_vendor_;
    std::optional<int> own_env_domain = env_domain_;
    if (const Node a = p["env"]) {
      if (!a.is_map()) a.fail("expected a mapping of NAME: value");
      for (const auto& [var, key, value] : a.entries()) {
        if (!is_env_name(var))
          key.fail(config::quote(var) + " is not a valid environment variable name");
        s.env[var] = subst(value, value.text());
        // The process's own environment beats the launcher's.
        const std::string& v = s.env[var];
        // Captured through a reference: clang 14 (the sanitize preset) cannot capture a
        // structured binding.
        const Node& at = value;
        const auto bad = [&](const std::string& m) { at.fail(m); };
        if (var == "FBSCHED_DDS_VENDOR" && !v.empty() && !over_.vendor)
          own_env_vendor = checked_vendor(v, bad);
        if (var == "FBSCHED_DDS_DOMAIN" && !v.empty() && !over_.domain)
          own_env_domain = checked_domain(v, bad);
      }
    }
    std::optional<std::string> own_vendor = file_vendor_;
    if (const Node a = p["vendor"]) own_vendor = vendor(a);
    std::tie(s.vendor, s.vendor_from) = pick_vendor(own_env_vendor, own_vendor);
    std::tie(s.domain, s.domain_from) = pick_domain(own_env_domain);

    if (const Node a = p["until"])
      s.until = a.choice<Until>({{"exit", Until::exit}, {"stop", Until::stop}});
    if (const Node a = p["start_delay"])
      s.start_delay = a.number([](double v) { return v >= 0.0; }, "must be >= 0 seconds");
    if (const Node a = p["restart"])
      s.restart =
          a.choice<Restart>({{"never", Restart::never}, {"on-failure", Restart::on_failure}});
    if (const Node a = p["restart_limit"]) {
      const double v =
          a.number([](double x) { return x >= 0.0 && x <= 1000.0 && x == std::floor(x); },
                   "must be a whole number in [0, 1000]");
      s.restart_limit = static_cast<int>(v);
    }
    if (const Node a = p["restart_backoff"])
      s.restart_backoff =
          a.number([](double v) { return v >= 0.0 && v <= kMaxRestartBackoff; },
                   "must be in [0, " + number_text(kMaxRestartBackoff) + "] seconds");
    if (const Node a = p["required"]) s.required = a.boolean();
    if (s.restart == Restart::never && (p["restart_limit"] || p["restart_backoff"]))
      (p["restart_limit"] ? p["restart_limit"] : p["restart_backoff"])
          .fail("has no effect without 'restart: on-failure'");
    if (const Node a = p["fbsched_args"]) s.fbsched_args = a.boolean();
    s.run_args = s.fbsched_args;
    if (const Node a = p["run_args"]) s.run_args = a.boolean();
    process_host(p, s);
    return s;
  }

  // ---- hosts: (docs/multi-host.md) ----

  // hosts: {NAME: {address: A}, ...}
  void hosts(const Node& a) {
    if (!a.is_map() || a.size() == 0) a.fail("expected a mapping of host NAME: {address: IPv4}");
    std::set<std::string> addresses;
    for (const auto& [name, key, value] : a.entries()) {
      if (!is_word(name)) key.fail(config::quote(name) + " is not a valid host name");
      value.expect_map({"address"});
      const Node addr = value["address"].require("missing key (the host's IPv4 address)");
      HostSpec h{name, subst(addr, addr.text()), key.line()};
      if (!is_ipv4(h.address))
        addr.fail(config::quote(h.address) + " is not an IPv4 address (a.b.c.d)");
      if (!addresses.insert(h.address).second)
        addr.fail("address " + h.address + " is given to two hosts");
      d_.hosts.push_back(std::move(h));
    }
  }

  void process_host(const Node& p, ProcessSpec& s) const {
    const Node a = p["host"];
    if (!a) {
      if (!d_.hosts.empty())
        p.fail("missing key 'host' (the deployment declares hosts:, so each process names one)");
      return;
    }
    s.host = a.text();
    if (d_.hosts.empty())
      a.fail("host " + config::quote(s.host) + ": the deployment has no hosts:");
    std::vector<std::string> names;
    for (const auto& h : d_.hosts) names.push_back(h.name);
    if (std::find(names.begin(), names.end(), s.host) == names.end())
      a.fail("unknown host " + config::quote(s.host) + " (hosts: " + join_list(names) + ")");
  }

  // --host NAME: keep that host's processes, remember the others.
  void select_host(const Node& top) {
    const std::string& want = *over_.host;
    if (d_.hosts.empty())
      top.fail("--host " + want + ": the deployment declares no hosts: (docs/multi-host.md)");
    std::vector<std::string> names;
    for (const auto& h : d_.hosts) names.push_back(h.name);
    if (std::find(names.begin(), names.end(), want) == names.end())
      throw ConfigError(file_, 0, 0, "hosts",
                        "--host " + want + ": unknown host (hosts: " + join_list(names) + ")");
    d_.this_host = want;
    std::vector<ProcessSpec> here;
    for (auto& p : d_.processes) (p.host == want ? here : d_.elsewhere).push_back(std::move(p));
    if (here.empty())
      throw ConfigError(file_, 0, 0, "hosts", "--host " + want + ": no process is placed on it");
    d_.processes = std::move(here);
  }

  static bool is_ipv4(const std::string& s) {
    in_addr a{};
    return ::inet_pton(AF_INET, s.c_str(), &a) == 1;
  }

  std::string resolve_command(const Node& a, const std::string& word) const {
    if (word.find('/') != std::string::npos) {
      const fs::path exe = absolute_normal(d_.deployment_dir / word);
      if (!is_executable_file(exe))
        a.fail("command " + exe.string() + " not found or not executable");
      return exe.string();
    }
    // A bare name is looked up on PATH now, so a typo fails before anything starts.
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path ? path : "/usr/bin:/bin");
    for (std::string dir; std::getline(dirs, dir, ':');) {
      if (!dir.empty() && is_executable_file(fs::path(dir) / word)) return word;
    }
    a.fail("command " + config::quote(word) + " not found on PATH");
  }

  // flag > environment > deployment > default.
  std::pair<std::string, std::string> pick_vendor(const std::optional<std::string>& env,
                                                  const std::optional<std::string>& file) const {
    if (over_.vendor) return {*over_.vendor, "--dds-vendor"};
    if (env) return {*env, "FBSCHED_DDS_VENDOR"};
    if (file) return {*file, "deployment"};
    return {default_vendor(), "default"};
  }
  std::pair<int, std::string> pick_domain(const std::optional<int>& env) const {
    if (over_.domain) return {*over_.domain, "--domain"};
    if (env) return {*env, "FBSCHED_DDS_DOMAIN"};
    if (file_domain_) return {*file_domain_, "deployment"};
    return {0, "default"};
  }

  // FBSCHED_DDS_VENDOR / FBSCHED_DDS_DOMAIN values; `fail` reports a bad one and does not return.
  template <typename Fail>
  static std::string checked_vendor(const std::string& v, Fail fail) {
    for (const auto& k : known_vendors())
      if (k == v) return v;
    fail("unknown vendor '" + v + "' (available: " + join_list(known_vendors()) + ")");
    return v;
  }
  template <typename Fail>
  static int checked_domain(const std::string& v, Fail fail) {
    int d = -1;
    const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
    if (ec != std::errc{} || p != v.data() + v.size() || d < 0 || d > kMaxDomain)
      fail("'" + v + "' is not a domain id in 0.." + std::to_string(kMaxDomain));
    return d;
  }

  // The launcher's own FBSCHED_DDS_VENDOR and FBSCHED_DDS_DOMAIN (empty counts as unset).
  static std::optional<std::string> launcher_env(const char* name) {
    const char* v = std::getenv(name);
    if (v == nullptr || *v == '\0') return std::nullopt;
    return std::string(v);
  }
  // Read only when no flag decides (as the components do): a flag wins over any value.
  std::optional<std::string> env_vendor() const {
    const auto v = over_.vendor ? std::nullopt : launcher_env("FBSCHED_DDS_VENDOR");
    if (!v) return std::nullopt;
    return checked_vendor(*v, [](const std::string& m) {
      throw ConfigError("environment", 0, 0, "FBSCHED_DDS_VENDOR", m);
    });
  }
  std::optional<int> env_domain() const {
    const auto v = over_.domain ? std::nullopt : launcher_env("FBSCHED_DDS_DOMAIN");
    if (!v) return std::nullopt;
    return checked_domain(*v, [](const std::string& m) {
      throw ConfigError("environment", 0, 0, "FBSCHED_DDS_DOMAIN", m);
    });
  }

  static std::string vendor(const Node& a) {
    std::string v = a.text();  // not const: returned by (implicit) move
    for (const auto& k : known_vendors())
      if (k == v) return v;
    a.fail("unknown vendor " + config::quote(v) + " (available: " + join_list(known_vendors()) +
           ")");
  }

  static std::int64_t domain(const Node& a) {
    const std::int64_t v = a.integer();
    if (v < 0 || v > kMaxDomain) a.fail("must lie in 0.." + std::to_string(kMaxDomain));
    return v;
  }

  std::vector<std::string> list(const Node& a) const {
    std::vector<std::string> out = a.texts();
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = subst(a[i], out[i]);
    return out;
  }

  // ${var} -> value; $${ -> literal ${. Unknown or not-yet-defined variables are errors.
  std::string subst(const Node& a, const std::string& s) const {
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
      if (end == std::string::npos) a.fail("unterminated '${' in " + config::quote(s));
      const std::string var = s.substr(i + 2, end - i - 2);
      const auto it = vars_.find(var);
      if (it == vars_.end()) {
        static const std::set<std::string> all{"name", "deployment_dir", "domain", "scenario",
                                               "out"};
        if (var == "scenario" && !has_scenario_)
          a.fail("${scenario} is used but the deployment names no 'scenario'");
        if (all.count(var) || is_run_parameter(var))
          a.fail("${" + var +
                 "} is not available here (it is defined after this key, or not at all)");
        a.fail("unknown variable ${" + var +
               "} (known: ${name}, ${deployment_dir}, ${domain}, ${scenario}, ${policy}, "
               "${noise}, ${seed}, ${duration}, ${out} and those under vars:)");
      }
      out += it->second;
      i = end;
    }
    return out;
  }

  std::string file_;
  fs::path bin_;
  const Overrides& over_;
  Deployment d_;
  // The launcher's FBSCHED_DDS_VENDOR / FBSCHED_DDS_DOMAIN and the top-level vendor: / domain:.
  std::optional<std::string> env_vendor_, file_vendor_;
  std::optional<int> env_domain_, file_domain_;
  std::map<std::string, std::string> vars_;
  bool has_scenario_ = false;
};

}  // namespace

Deployment parse_deployment(const std::string& yaml, const std::string& name,
                            const fs::path& base_dir, const fs::path& bin_dir,
                            const Overrides& overrides) {
  return Parser(base_dir, bin_dir, overrides).parse(config::parse_yaml(yaml, name));
}

void check_security(const Deployment& d) {
  if (!d.security) return;
  const std::string key = d.security->from == "deployment" ? "security.dir" : "--security-dir";
  for (const auto& p : d.processes) {
    const auto it = p.env.find(kSecurityEnv);
    if (it == p.env.end() || it->second.empty()) continue;
    // The governance and permissions cover domains 0..230: Cyclone DDS 0.10's
    // access control parses no higher id.
    if (p.domain > 230)
      throw ConfigError(d.source.string(), d.security->line, 0, key,
                        "process '" + p.name + "' is on domain " + std::to_string(p.domain) +
                            ": with DDS Security on, use a domain in 0..230");
    std::error_code ec;
    if (!fs::is_regular_file(fs::path(it->second) / "cert.pem", ec))
      throw ConfigError(d.source.string(), d.security->line, 0, key,
                        "no identity for process '" + p.name + "' in " + d.security->dir.string() +
                            " (create it with `fbsched security init " +
                            shell_quote(d.security->dir.string()) + " " +
                            shell_quote(d.source.string()) + "`)");
  }
}

Deployment load_deployment(const fs::path& file, const fs::path& bin_dir,
                           const Overrides& overrides) {
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  return Parser(dir, bin_dir, overrides).parse(config::load_yaml(file, "deployment file"));
}

std::optional<config::Scenario> load_run_scenario(const Deployment& d) {
  if (d.scenario.empty()) return std::nullopt;
  config::Scenario sc = config::load_scenario(d.scenario);
  if (!d.run) return sc;
  // The same overrides every component applies to the same file.
  const RunParameters& r = *d.run;
  if (r.duration && *r.duration < sc.sample_period)
    throw ConfigError(d.source.string(), 0, 0, "run.duration",
                      number_text(*r.duration) +
                          " s is shorter than the scenario's metrics.sample_period (" +
                          number_text(sc.sample_period) + " s)");
  config::apply(sc, r);
  return sc;
}

void assign_run_id(Deployment& d, const Overrides& overrides) {
  const auto valid = [](const std::string& id) {
    return !id.empty() && id.size() <= 32 && std::all_of(id.begin(), id.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
    });
  };
  const char* env = std::getenv("FBSCHED_RUN_ID");
  if (overrides.run_id) {
    d.run_id = *overrides.run_id;
    d.run_id_from = "--run-id";
  } else if (env != nullptr && *env != '\0') {
    d.run_id = env;
    d.run_id_from = "FBSCHED_RUN_ID";
  } else if (!d.this_host.empty()) {
    // Multi-host (--host): every host's launcher of the run must name the same
    // run, and none can tell the others a random one, so the id is derived from
    // what they share: the deployment's name and domain (FNV-1a, 48 bits).
    std::uint64_t h = 14695981039346656037ULL;
    for (const char c : d.name + '\n' + std::to_string(d.domain)) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ULL;
    }
    char buf[16];
    std::snprintf(buf, sizeof buf, "h%012llx",
                  static_cast<unsigned long long>(h & 0xffffffffffffULL));
    d.run_id = buf;
    d.run_id_from = "deployment";
  } else {
    std::random_device rd;
    std::uint64_t bits =
        (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
        static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
        (static_cast<std::uint64_t>(::getpid()) << 20);
    char buf[16];
    std::snprintf(buf, sizeof buf, "r%012llx",
                  static_cast<unsigned long long>(bits & 0xffffffffffffULL));
    d.run_id = buf;
    d.run_id_from = "generated";
  }
  if (!valid(d.run_id))
    throw ConfigError(
        d.run_id_from == "--run-id" ? "command line" : "environment", 0, 0, d.run_id_from,
        "bad run id '" + d.run_id + "' (expected 1..32 characters of A-Z a-z 0-9 _ . -)");
}

std::vector<std::string> run_arguments(const Deployment& d) {
  if (!d.run) return {};
  std::vector<std::string> out;
  const auto add = [&](const char* option, const std::string& value) {
    out.insert(out.end(), {option, value});
  };
  const RunParameters& r = *d.run;
  add("--scenario", d.scenario.string());
  if (r.policy) add("--policy", *r.policy);
  if (r.policy_plugin) add("--policy-plugin", r.policy_plugin->string());
  if (r.noise) add("--noise", number_text(*r.noise));
  if (r.seed) add("--seed", std::to_string(*r.seed));
  if (r.duration) add("--duration", number_text(*r.duration));
  return out;
}

namespace {
// Issue 10: an executor obeys only the deployment's schedulers (the processes
// of component scheduler, by name), unless its own args bind it already.
void bind_executor(const Deployment& d, const ProcessSpec& p, std::vector<std::string>& argv) {
  if (p.component != "executor") return;
  const auto given = std::any_of(p.args.begin(), p.args.end(), [](const std::string& a) {
    return a == "--scheduler-id" || a.rfind("--scheduler-id=", 0) == 0;
  });
  std::string ids;
  for (const auto* list : {&d.processes, &d.elsewhere})  // with --host, all hosts' schedulers
    for (const auto& q : *list)
      if (q.component == "scheduler") ids += (ids.empty() ? "" : ",") + q.name;
  if (!given && !ids.empty()) argv.insert(argv.end(), {"--scheduler-id", ids});
}
}  // namespace

std::vector<std::string> command_line(const Deployment& d, const ProcessSpec& p) {
  std::vector<std::string> argv{p.executable};
  argv.insert(argv.end(), p.args.begin(), p.args.end());
  if (p.run_args) {
    // The run parameters, except those the process's own args already give.
    const std::vector<std::string> run = run_arguments(d);
    for (std::size_t i = 0; i + 1 < run.size(); i += 2) {
      const bool own = std::any_of(p.args.begin(), p.args.end(), [&](const std::string& a) {
        return a == run[i] || a.rfind(run[i] + "=", 0) == 0;
      });
      if (!own) argv.insert(argv.end(), {run[i], run[i + 1]});
    }
  }
  if (p.fbsched_args) {
    argv.insert(argv.end(), {"--dds-vendor", p.vendor, "--dds-domain", std::to_string(p.domain),
                             "--id", p.name});
    if (!d.run_id.empty()) argv.insert(argv.end(), {"--run-id", d.run_id});
    bind_executor(d, p, argv);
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
