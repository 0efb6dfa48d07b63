// SPDX-License-Identifier: Apache-2.0
// fbsched-launch: starts a deployment's processes, shows their state, stops them all at the end.
#include <fcntl.h>
#include <pwd.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fbsched/component/cli.hpp"
#include "fbsched/launch/deployment.hpp"
#include "fbsched/launch/network.hpp"
#include "fbsched/launch/supervisor.hpp"
#include "fbsched/report/table.hpp"

namespace {

namespace fs = std::filesystem;
namespace launch = fbsched::launch;

using fbsched::component::Cli;
using fbsched::component::UsageError;

void add_options(Cli& cli) {
  cli.positional("DEPLOYMENT", "deployment file (YAML, docs/deploy.md)")
      .option("--domain", "N",
              "DDS domain id 0..232 for every process (before FBSCHED_DDS_DOMAIN and domain:)")
      .option("--dds-vendor", "V",
              "DDS vendor for every process: fastdds | cyclonedds (before FBSCHED_DDS_VENDOR and "
              "vendor:)")
      .option("--transport", "udp|shm",
              "udp: loopback UDP (default); shm: the vendors' shared-memory transports, with "
              "iox-roudi for Cyclone DDS (replaces transport:)")
      .option("--run-id", "ID",
              "the run's id, which names its DDS partition (before FBSCHED_RUN_ID; default: a "
              "fresh random one, so runs on one domain never mix)")
      .option("--out", "DIR", "output directory, logs in DIR/logs (replaces out:)")
      .option("--security-dir", "DIR",
              "DDS Security on, with the identities that `fbsched security init DIR DEPLOYMENT` "
              "wrote (replaces security.dir; docs/security.md)")
      .option("--grace", "S", "seconds between SIGTERM and SIGKILL when stopping (default 3)")
      .option("--timeout", "S", "wall-clock limit of the whole run (replaces timeout:)")
      .repeatable("--set", "NAME=VALUE",
                  "replace a variable declared under vars:, or a run parameter: policy, "
                  "policy_plugin, noise, seed, duration (repeatable)")
      .option("--host", "NAME",
              "run only the processes placed on host NAME (hosts:, docs/multi-host.md), with "
              "network configuration generated for it")
      .option("--wait-for-observers", "N",
              "hold the run start until N outside readers (monitors) matched the run control "
              "(fbsched/time_control); the executor fails naming them after its --peer-timeout")
      .flag("--quiet", "print only errors and the final results table (no live status)")
      .flag("--accept-degraded",
            "exit 0 when the run completed with a degraded result (exit 3 otherwise); a "
            "diverged run always exits 4")
      .flag("--dry-run", "print each process's command line and environment, start nothing")
      .footer(
          "Exit status: 128+N when stopped by signal N (130 for Ctrl-C, 143 for SIGTERM); "
          "2 also for a bad deployment or scenario.");
}

double parse_seconds(const std::string& opt, const std::string& s, bool allow_zero) {
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size() || !std::isfinite(v))
    throw UsageError(opt + ": '" + s + "' is not a number of seconds");
  if (v < 0.0 || (!allow_zero && v == 0.0))
    throw UsageError(opt + ": must be " + (allow_zero ? ">= 0" : "> 0"));
  return v;
}

struct Options {
  fs::path deployment;
  launch::Overrides overrides;
  launch::SupervisorOptions supervisor;
  bool dry_run = false;
  /// --wait-for-observers N: passed to every executor and plant process.
  int observers = 0;
};

Options options(const Cli& cli) {
  Options o;
  o.deployment = *cli.get("DEPLOYMENT");
  if (cli.has("--quiet")) o.supervisor.display = launch::DisplayMode::quiet;
  o.supervisor.accept_degraded = cli.has("--accept-degraded");
  o.dry_run = cli.has("--dry-run");
  if (const auto v = cli.get("--domain")) {
    int d = -1;
    const auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), d);
    if (ec != std::errc{} || p != v->data() + v->size() || d < 0 || d > 232)
      throw UsageError("--domain: '" + *v + "' is not a domain id in 0..232");
    o.overrides.domain = d;
  }
  if (const auto v = cli.get("--dds-vendor")) {
    bool known = false;
    std::string list;
    for (const auto& k : launch::known_vendors()) {
      known = known || k == *v;
      list += (list.empty() ? "" : ", ") + k;
    }
    if (!known)
      throw UsageError(std::string("--dds-vendor: unknown vendor '")
                           .append(*v)
                           .append("' (available: ")
                           .append(list)
                           .append(")"));
    o.overrides.vendor = *v;
  }
  if (const auto v = cli.get("--transport")) {
    if (*v != "udp" && *v != "shm")
      throw UsageError("--transport: expected udp or shm, got '" + *v + "'");
    o.overrides.transport = *v;
  }
  if (const auto v = cli.get("--run-id")) o.overrides.run_id = *v;
  if (const auto v = cli.get("--out")) {
    if (v->empty()) throw UsageError("--out: must not be empty");
    o.overrides.out = *v;
  }
  if (const auto v = cli.get("--security-dir")) {
    if (v->empty()) throw UsageError("--security-dir: must not be empty");
    o.overrides.security_dir = *v;
  }
  for (const auto& v : cli.all("--set")) {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--set: expected NAME=VALUE, got '" + v + "'");
    o.overrides.vars[v.substr(0, eq)] = v.substr(eq + 1);
  }
  if (const auto v = cli.get("--host")) {
    if (v->empty()) throw UsageError("--host: must not be empty");
    o.overrides.host = *v;
  }
  if (const auto v = cli.get("--wait-for-observers")) {
    const auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), o.observers);
    if (ec != std::errc{} || p != v->data() + v->size() || o.observers < 0 || o.observers > 64)
      throw UsageError("--wait-for-observers: '" + *v + "' is not a count in 0..64");
  }
  if (const auto v = cli.get("--grace")) o.supervisor.grace = parse_seconds("--grace", *v, true);
  if (const auto v = cli.get("--timeout"))
    o.overrides.timeout = parse_seconds("--timeout", *v, false);
  return o;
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
            << " (from " << d.domain_from << "), run id " << d.run_id << " (from " << d.run_id_from
            << "), out " << d.out.string();
  if (d.timeout) std::cout << ", timeout " << *d.timeout << " s";
  if (!d.summary.empty()) std::cout << ", summary " << d.summary.string();
  if (d.security)
    std::cout << ", DDS Security on (identities in " << d.security->dir.string() << ", from "
              << d.security->from << ")";
  if (d.transport != "udp") std::cout << ", transport " << d.transport;
  std::cout << "\n";
  if (scenario) {
    std::cout << "# scenario " << scenario->name << " (" << d.scenario.string() << ") checked";
    if (d.run)  // what every component will run: the scenario with the run block applied
      std::cout << ": policy "
                << (scenario->scheduler.policy.name.empty()  // named by its plug-in when loaded
                        ? "from plug-in " + scenario->scheduler.policy_plugin.string()
                        : scenario->scheduler.policy.name)
                << ", noise " << scenario->utilisation_noise << ", seed " << scenario->seed
                << ", duration " << scenario->duration << " s";
    std::cout << "\n";
  }
  for (const auto& p : d.processes) {
    std::cout << "# " << p.name << ": vendor " << p.vendor << " (from " << p.vendor_from
              << "), domain " << p.domain << " (from " << p.domain_from << "), until "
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

// One shared-memory run at a time on this host: iceoryx allows one RouDi, and
// the clean-up below removes what a RouDi leaves. Held until the process exits.
void lock_shared_memory() {
  const char* path = "/tmp/fbsched-roudi.lock";
  const int fd = ::open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0)
    throw std::runtime_error(std::string("cannot open ") + path + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return;
  std::cerr << "fbsched-launch: waiting for another shared-memory run (" << path << ")\n";
  if (::flock(fd, LOCK_EX) != 0)
    throw std::runtime_error(std::string("cannot lock ") + path + ": " + std::strerror(errno));
}

// iceoryx allows one RouDi per host, and holds this lock while it runs.
void check_no_roudi() {
  const char* path = "/tmp/iox-unique-roudi.lock";
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  if (held)
    throw std::runtime_error(std::string("transport shm: another iox-roudi runs on this host (") +
                             path +
                             " is locked); fbsched-launch starts and stops its own: stop that one");
}

// What iox-roudi leaves when it is killed (a clean stop removes it all itself).
void remove_roudi_leftovers() {
  std::vector<fs::path> leftovers{"/dev/shm/iceoryx_mgmt", "/tmp/roudi", "/tmp/roudi.lock",
                                  "/tmp/iox-unique-roudi.lock"};
  if (const passwd* pw = ::getpwuid(::geteuid()))
    leftovers.emplace_back(fs::path("/dev/shm") / pw->pw_name);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/tmp", ec))
    if (e.path().filename().string().rfind("iceoryx_rt_", 0) == 0) leftovers.push_back(e.path());
  for (const auto& p : leftovers)
    if (fs::remove(p, ec))
      std::cerr << "fbsched-launch: removed " << p.string() << " (left by iox-roudi)\n";
}

// `fastdds shm clean`: removes the segments of Fast DDS processes that died.
void clean_fastdds_shm() {
  const char* argv[] = {"fastdds", "shm", "clean", nullptr};
  pid_t pid = 0;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  const int rc = ::posix_spawnp(&pid, "fastdds", &fa, nullptr, const_cast<char**>(argv), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    std::cerr << "fbsched-launch: warning: cannot run 'fastdds shm clean' (Debian package "
                 "fastdds-tools): "
              << std::strerror(rc) << "\n";
    return;
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
    std::cerr << "fbsched-launch: warning: 'fastdds shm clean' " << launch::describe_wait_status(st)
              << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  Cli cli("fbsched-launch",
          "Starts a deployment's processes, shows their state, stops them all at the end, and "
          "prints the run's results (docs/deploy.md).");
  add_options(cli);
  if (auto code = cli.parse(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr))
    return *code;
  try {
    const Options opt = options(cli);
    // Step 1: read and check everything before anything starts: the deployment,
    // then its scenario with the run parameters, as every component will read it.
    launch::Deployment d = launch::load_deployment(opt.deployment, bin_dir(argv[0]), opt.overrides);
    launch::check_security(d);
    launch::assign_run_id(d, opt.overrides);
    // The executor holds the run start (it owns the run control): it waits for the observers.
    // A plant waits too, before it answers the start-up handshake: its own writers must have
    // matched them (the grid trace, the outputs), or an observer misses the first samples.
    if (opt.observers > 0) {
      bool executor = false;
      for (auto& p : d.processes)
        if (p.component == "executor" || p.component == "plant") {
          p.args.insert(p.args.end(), {"--wait-for-observers", std::to_string(opt.observers)});
          executor = executor || p.component == "executor";
        }
      if (!executor && !opt.overrides.host)
        throw UsageError(
            "--wait-for-observers: the deployment has no executor process, which "
            "holds the run start");
    }
    // Multi-host (--host): this host's network configuration and the run-wide watch.
    const auto network = launch::host_network(d, opt.observers);
    launch::add_watch_process(d, bin_dir(argv[0]));
    const std::optional<fbsched::config::Scenario> scenario = launch::load_run_scenario(d);
    if (network && !opt.dry_run) launch::write_host_network(*network);
    if (opt.dry_run) {
      if (network)
        std::cout << "# host " << network->host.name << " (" << network->host.address
                  << "): network configuration " << network->cyclonedds_file.string() << ", "
                  << network->fastdds_file.string() << " (participant cap " << network->cap
                  << "; not written by --dry-run)\n";
      print_dry_run(d, scenario);
      return fbsched::component::kExitOk;
    }
    // Step 2: run it to the end.
    if (d.roudi) {
      lock_shared_memory();
      check_no_roudi();
      remove_roudi_leftovers();  // of a RouDi that was killed: no RouDi runs now
    }
    // Every process, components and commands, inherits the run id; components
    // also get --run-id (command_line()).
    ::setenv("FBSCHED_RUN_ID", d.run_id.c_str(), 1);
    if (opt.supervisor.display != launch::DisplayMode::quiet)
      std::cout << "fbsched-launch: run " << d.run_id << " (" << d.run_id_from
                << "): DDS partition fbsched.run." << d.run_id << " on domain " << d.domain << "\n";
    const launch::Outcome outcome = launch::supervise(d, opt.supervisor);
    if (d.roudi) remove_roudi_leftovers();
    if (d.fastdds_shm) clean_fastdds_shm();
    const bool invalid_result = outcome.ending == launch::Ending::success;
    if (outcome.exit_code != 0 && !invalid_result) {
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
    if (outcome.exit_code != 0)
      std::cerr << "fbsched-launch: the result is not valid: " << outcome.reason << "\n";
    return outcome.exit_code;
  } catch (const UsageError& e) {
    std::cerr << "fbsched-launch: " << e.what() << " (see --help)\n";
    return fbsched::component::kExitUsage;
  } catch (const launch::ConfigError& e) {
    std::cerr << "fbsched-launch: " << e.what() << "\n";
    return fbsched::component::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "fbsched-launch: " << e.what() << "\n";
    return fbsched::component::kExitFailed;
  }
}
