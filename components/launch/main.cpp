// SPDX-License-Identifier: Apache-2.0
// fbsched-launch: starts a deployment's processes, shows their state, stops them all at the end.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fbsched/launch/deployment.hpp"
#include "fbsched/launch/supervisor.hpp"
#include "fbsched/report/table.hpp"
#include "fbsched/version.hpp"

namespace {

namespace fs = std::filesystem;
namespace launch = fbsched::launch;

constexpr const char* kUsage = R"(usage: fbsched-launch DEPLOYMENT.yaml [options]
  --domain N        DDS domain id for every process (overrides the file)
  --dds-vendor V    DDS vendor for every process: fastdds | cyclonedds
  --out DIR         output directory (logs in DIR/logs), overrides the file
  --grace S         seconds between SIGTERM and SIGKILL when stopping (default 3)
  --timeout S       wall-clock limit of the whole run (overrides the file)
  --set NAME=VALUE  replace a variable declared under the deployment's vars:,
                    or a run parameter: policy, noise, seed, duration
  --quiet           print only errors and the final results table
  --dry-run         print the command lines and environments, start nothing
exit status: 0 success, 1 the run failed or timed out, 2 bad usage, deployment or scenario,
             128+N stopped by signal N (130 for Ctrl-C)
)";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parse_seconds(const std::string& opt, const std::string& s, bool allow_zero) {
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size() || !std::isfinite(v))
    throw UsageError(opt + ": '" + s + "' is not a number of seconds");
  if (v < 0.0 || (!allow_zero && v == 0.0))
    throw UsageError(opt + ": must be " + (allow_zero ? ">= 0" : "> 0"));
  return v;
}

struct Cli {
  fs::path deployment;
  launch::Overrides overrides;
  launch::SupervisorOptions supervisor;
  bool dry_run = false;
  bool help = false;
};

Cli parse_cli(const std::vector<std::string>& argv) {
  Cli cli;
  std::vector<std::string> positional;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    std::optional<std::string> inline_value;
    if (const auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
      inline_value = a.substr(eq + 1);
      a.resize(eq);
    }
    const auto value = [&]() -> std::string {
      if (inline_value) return *inline_value;
      if (i + 1 >= argv.size()) throw UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      cli.help = true;
    } else if (a == "--quiet") {
      cli.supervisor.display = launch::DisplayMode::quiet;
    } else if (a == "--dry-run") {
      cli.dry_run = true;
    } else if (a == "--domain") {
      const std::string v = value();
      int d = -1;
      const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
      if (ec != std::errc{} || p != v.data() + v.size() || d < 0 || d > 232)
        throw UsageError("--domain: '" + v + "' is not a domain id in 0..232");
      cli.overrides.domain = d;
    } else if (a == "--dds-vendor") {
      const std::string v = value();
      bool known = false;
      std::string list;
      for (const auto& k : launch::known_vendors()) {
        known = known || k == v;
        list += (list.empty() ? "" : ", ") + k;
      }
      if (!known)
        throw UsageError(std::string("--dds-vendor: unknown vendor '")
                             .append(v)
                             .append("' (available: ")
                             .append(list)
                             .append(")"));
      cli.overrides.vendor = v;
    } else if (a == "--out") {
      const std::string v = value();
      if (v.empty()) throw UsageError("--out: must not be empty");
      cli.overrides.out = v;
    } else if (a == "--set") {
      const std::string v = value();
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0)
        throw UsageError("--set: expected NAME=VALUE, got '" + v + "'");
      cli.overrides.vars[v.substr(0, eq)] = v.substr(eq + 1);
    } else if (a == "--grace") {
      cli.supervisor.grace = parse_seconds(a, value(), true);
    } else if (a == "--timeout") {
      cli.overrides.timeout = parse_seconds(a, value(), false);
    } else if (a.rfind('-', 0) == 0 && a != "-") {
      throw UsageError("unknown option " + a);
    } else {
      positional.push_back(a);
    }
  }
  if (cli.help) return cli;
  if (positional.size() != 1)
    throw UsageError(positional.empty() ? "missing DEPLOYMENT.yaml" : "give one deployment file");
  cli.deployment = positional.front();
  return cli;
}

// The components live next to this executable (CMake puts every executable in <build>/bin).
fs::path bin_dir(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) return self.parent_path();
  return fs::absolute(argv0).parent_path();
}

void print_dry_run(const launch::Deployment& d,
                   const std::optional<fbsched::config::Scenario>& scenario) {
  std::cout << "# deployment " << d.name << " (" << d.source.string() << "): domain " << d.domain
            << ", out " << d.out.string();
  if (d.timeout) std::cout << ", timeout " << *d.timeout << " s";
  if (!d.summary.empty()) std::cout << ", summary " << d.summary.string();
  std::cout << "\n";
  if (scenario) {
    std::cout << "# scenario " << scenario->name << " (" << d.scenario.string() << ") checked";
    if (d.run)  // what every component will run: the scenario with the run block applied
      std::cout << ": policy " << scenario->scheduler.policy.name << ", noise "
                << scenario->utilisation_noise << ", seed " << scenario->seed << ", duration "
                << scenario->duration << " s";
    std::cout << "\n";
  }
  for (const auto& p : d.processes) {
    std::cout << "# " << p.name << ": vendor " << p.vendor << ", until "
              << (p.until == launch::Until::exit ? "exit" : "stop") << ", start_delay "
              << p.start_delay << " s, log " << launch::log_file(d, p).string() << "\n";
    std::string line;
    if (!p.env.empty()) {
      line = "env";
      for (const auto& [k, v] : p.env)
        line.append(" ").append(launch::shell_quote(std::string(k).append("=").append(v)));
    }
    for (const auto& w : launch::command_line(d, p))
      line += (line.empty() ? "" : " ") + launch::shell_quote(w);
    std::cout << line << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string_view(argv[1]) == "--version") {
    std::cout << fbsched::version_text("fbsched-launch");
    return 0;
  }
  try {
    const Cli cli = parse_cli(std::vector<std::string>(argv + 1, argv + argc));
    if (cli.help) {
      std::cout << kUsage;
      return 0;
    }
    // Step 1: read and check everything before anything starts: the deployment,
    // then its scenario with the run parameters, as every component will read it.
    const launch::Deployment d =
        launch::load_deployment(cli.deployment, bin_dir(argv[0]), cli.overrides);
    const std::optional<fbsched::config::Scenario> scenario = launch::load_run_scenario(d);
    if (cli.dry_run) {
      print_dry_run(d, scenario);
      return 0;
    }
    // Step 2: run it to the end.
    const launch::Outcome outcome = launch::supervise(d, cli.supervisor);
    if (outcome.exit_code != 0) {
      std::cerr << "fbsched-launch: run failed: " << outcome.reason << "\n";
      return outcome.exit_code;
    }
    // Step 3: the results, if the run wrote any.
    if (!d.summary.empty()) {
      std::error_code ec;
      if (fs::exists(d.summary, ec)) {
        fbsched::report::print_run(std::cout, fbsched::report::read_summary(d.summary));
      } else {
        std::cerr << "fbsched-launch: no results table: " << d.summary.string()
                  << " was not written\n";
      }
    }
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "fbsched-launch: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const launch::ConfigError& e) {
    std::cerr << "fbsched-launch: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fbsched-launch: " << e.what() << "\n";
    return 1;
  }
}
