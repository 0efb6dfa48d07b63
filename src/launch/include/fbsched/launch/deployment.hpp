// SPDX-License-Identifier: Apache-2.0
#pragma once
// A deployment: which processes `fbsched-launch` starts, how, and when the run ends.
// Plain data, read from YAML and validated up front, so that nothing starts
// unless the whole file is right. No DDS here: the vendor is only a word that
// is passed on to each component's command line.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"  // Scenario; ConfigError: "file:line:col: key: message"

namespace fbsched::launch {

using config::ConfigError;

/// Vendors a deployment may name. The launcher does not link them; it checks
/// the spelling so that a typo fails before any process starts.
[[nodiscard]] const std::vector<std::string>& known_vendors();
/// The build's default vendor (CMake FBSCHED_DEFAULT_DDS_VENDOR), as the components have it.
[[nodiscard]] std::string default_vendor();

/// How a process takes part in ending the run.
enum class Until {
  /// The run ends once every `until: exit` process has exited 0.
  exit,
  /// A server: it runs until the launcher stops it with SIGTERM at the end.
  stop,
};

/// A machine of a multi-host deployment (`hosts:`, docs/multi-host.md).
struct HostSpec {
  /// Unique word; what `host:` of a process and `fbsched-launch --host` name.
  std::string name;
  /// The IPv4 address its participants use: DDS binds to it and every other host's
  /// participants reach this host's through it.
  std::string address;
  int line = 0;
};

/// What the launcher does when a process fails during the run.
enum class Restart {
  /// Nothing: a required process's failure ends the run.
  never,
  /// Start it again after a back-off, up to a limit.
  on_failure,
};

/// The longest wait before a restart [s]: the doubling back-off stops there.
inline constexpr double kMaxRestartBackoff = 30.0;

struct ProcessSpec {
  /// Unique; names the log file and is passed as `--id`.
  std::string name;
  /// `host:`: the host it runs on; empty when the deployment declares no `hosts:`.
  std::string host;
  /// `component:` value (runs `fbsched-<component>` from the bin dir); empty for `command:`.
  std::string component;
  /// Resolved executable: absolute path for components and for `command:`
  /// entries with a slash, a bare name (looked up on PATH) otherwise.
  std::string executable;
  /// Arguments after the executable, variables substituted, fbsched arguments not yet added.
  std::vector<std::string> args;
  /// DDS vendor, resolved as in ROS 2 (docs/deploy.md): --dds-vendor, then
  /// FBSCHED_DDS_VENDOR (this process's env:, then the launcher's environment),
  /// then this process's vendor:, then the top-level vendor:, then the build default.
  std::string vendor;
  /// Where `vendor` came from: "--dds-vendor", "FBSCHED_DDS_VENDOR", "deployment", "default".
  std::string vendor_from;
  /// DDS domain id, resolved the same way: --domain, then FBSCHED_DDS_DOMAIN (this
  /// process's env:, then the launcher's), then the top-level domain:, then 0.
  int domain = 0;
  /// Where `domain` came from: "--domain", "FBSCHED_DDS_DOMAIN", "deployment", "default".
  std::string domain_from;
  /// Extra environment, on top of the launcher's own.
  std::map<std::string, std::string> env;
  Until until = Until::exit;
  /// Seconds after the run starts before this process is started.
  double start_delay = 0.0;
  /// `restart:` what the launcher does when the process fails (exits non-zero other
  /// than 3/4, or dies by a signal) before the run ends: like systemd's Restart=.
  Restart restart = Restart::never;
  /// `restart_limit:` restarts at most, over the run (on-failure only).
  int restart_limit = 3;
  /// `restart_backoff:` seconds before the first restart; each further one waits twice
  /// as long as the one before, at most `kMaxRestartBackoff`.
  double restart_backoff = 0.5;
  /// `required:` whether the run can go on without this process. A required process
  /// that fails (with no restart left) ends the run; one that is not required is left
  /// dead and the run goes on.
  bool required = true;
  /// Append `--dds-vendor V --dds-domain N --id NAME` (default: true for components, false
  /// for commands).
  bool fbsched_args = true;
  /// Append the run arguments (run_arguments()); default: fbsched_args.
  bool run_args = true;
  /// Non-empty: the processes listed after this one start only once it has
  /// printed a line containing this text (stdout or stderr).
  std::string ready_line;
  /// Stopped only once every other process has exited (a service the others use).
  bool stop_last = false;
  /// Line of the entry in the deployment file, for messages.
  int line = 0;
};

/// The `run:` block: the scenario (Deployment::scenario) and the overrides of
/// its numbers, named once for the whole deployment (or by --set NAME=VALUE).
/// Every process with `run_args` is given the same ones (see command_line()).
/// `run:` keys policy, noise (in [0, 1]), seed (>= 0) and duration (in [0.001, 1e6] s).
using RunParameters = config::RunOverrides;

/// The `security:` section (docs/security.md): DDS Security for every process.
struct SecuritySpec {
  /// Absolute directory written by `fbsched security init DIR DEPLOYMENT`; each
  /// process runs on the identity DIR/identities/<name> (FBSCHED_DDS_SECURITY).
  std::filesystem::path dir;
  /// Where it came from: "deployment" (security.dir) or "--security-dir".
  std::string from;
  /// Line of `security:` (0 from --security-dir), for messages.
  int line = 0;
};

/// The environment variable through which a component gets its identity directory.
inline constexpr const char* kSecurityEnv = "FBSCHED_DDS_SECURITY";

struct Deployment {
  /// `name:`, or the file's stem.
  std::string name;
  /// File it was read from.
  std::filesystem::path source;
  /// Absolute directory of the file; relative paths in it are resolved against it.
  std::filesystem::path deployment_dir;
  /// Vendor of a process that names none, resolved like ProcessSpec::vendor
  /// with the launcher's environment: --dds-vendor, FBSCHED_DDS_VENDOR, the
  /// top-level vendor:, the build default (default_vendor()).
  std::string vendor;
  std::string vendor_from;
  /// DDS domain id 0..232 and `${domain}`: --domain, FBSCHED_DDS_DOMAIN, domain:, 0.
  int domain = 0;
  std::string domain_from;
  /// Absolute scenario path (`run.scenario`, or the older top-level `scenario`);
  /// empty when the deployment names none.
  std::filesystem::path scenario;
  /// The `run:` block; nullopt without one (then no run arguments are passed).
  std::optional<RunParameters> run;
  /// Absolute output directory; logs go to `<out>/logs/<name>.log`.
  std::filesystem::path out;
  /// Absolute summary.json to print at the end; empty for none.
  std::filesystem::path summary;
  /// Wall-clock limit of the whole run [s]; nullopt for none.
  std::optional<double> timeout;
  /// `transport:` "udp" (loopback, the default) or "shm": every process gets
  /// FBSCHED_DDS_TRANSPORT=shm (unless its env: sets it), and with any Cyclone
  /// DDS process the launcher runs iox-roudi first (process kRoudiName).
  std::string transport = "udp";
  /// A process kRoudiName runs iox-roudi: the launcher removes what it leaves behind.
  bool roudi = false;
  /// Some process uses Fast DDS with shared memory: the launcher runs `fastdds shm clean` after.
  bool fastdds_shm = false;
  /// The processes to start here: every process, or with --host only that host's.
  std::vector<ProcessSpec> processes;
  /// DDS Security; nullopt when off. When on, every process without an
  /// FBSCHED_DDS_SECURITY of its own in env: gets its identity directory there.
  std::optional<SecuritySpec> security;
  /// `hosts:`, in file order; empty for a single-machine deployment.
  std::vector<HostSpec> hosts;
  /// --host NAME: the host this launcher runs; empty without --host (everything local).
  std::string this_host;
  /// With --host: the processes of the other hosts (not started here, shown in the status).
  std::vector<ProcessSpec> elsewhere;
  /// The run's id (issue 10): components get `--run-id ID`, every process
  /// FBSCHED_RUN_ID, which puts all their endpoints in the run's own DDS
  /// partition, so two runs on one domain never mix. Empty (no partition)
  /// until assign_run_id() sets it; fbsched-launch always does.
  std::string run_id;
  /// Where run_id came from: "--run-id", "FBSCHED_RUN_ID", "deployment" (--host)
  /// or "generated".
  std::string run_id_from;
};

/// The name of the iox-roudi process of a `transport: shm` deployment.
inline constexpr const char* kRoudiName = "roudi";

/// Command-line settings that win over the file.
struct Overrides {
  std::optional<int> domain;
  /// Replaces every process's vendor.
  std::optional<std::string> vendor;
  /// Relative to the current directory.
  std::optional<std::filesystem::path> out;
  std::optional<double> timeout;
  /// --transport udp|shm: replaces `transport:`.
  std::optional<std::string> transport;
  /// --run-id ID (before FBSCHED_RUN_ID; otherwise a fresh one is generated).
  std::optional<std::string> run_id;
  /// --set NAME=VALUE: replaces the value of a variable declared under `vars:`,
  /// or, with a `run:` block, a run parameter (policy, policy_plugin, noise, seed, duration).
  std::map<std::string, std::string> vars;
  /// --security-dir DIR: turns DDS Security on (or replaces security.dir); relative
  /// to the current directory.
  std::optional<std::filesystem::path> security_dir;
  /// --host NAME: start only the processes placed on host NAME (`hosts:`).
  std::optional<std::string> host;
};

/// Reads and validates a deployment. `bin_dir` is where the component
/// executables live (the launcher's own directory). Checks that every
/// executable exists and is executable. Reads FBSCHED_DDS_VENDOR and
/// FBSCHED_DDS_DOMAIN from the environment (see ProcessSpec::vendor). Throws
/// ConfigError naming the file, line and key (or the environment variable);
/// the message is one line.
[[nodiscard]] Deployment load_deployment(const std::filesystem::path& file,
                                         const std::filesystem::path& bin_dir,
                                         const Overrides& overrides = {});
/// The same from a string; `name` stands in for the file name in messages and
/// `base_dir` for its directory.
[[nodiscard]] Deployment parse_deployment(const std::string& yaml, const std::string& name,
                                          const std::filesystem::path& base_dir,
                                          const std::filesystem::path& bin_dir,
                                          const Overrides& overrides = {});

/// The deployment's scenario as every component will run it: config::load_scenario()
/// of `d.scenario`, with the run parameters applied. The launcher calls this
/// before it starts anything, so that a bad scenario starts nothing. nullopt
/// when the deployment names no scenario. Throws ConfigError
/// ("scenario.yaml:line:col: key: message").
[[nodiscard]] std::optional<config::Scenario> load_run_scenario(const Deployment& d);

/// Sets d.run_id: `overrides.run_id`, then the launcher's FBSCHED_RUN_ID; then,
/// with --host (d.this_host), one derived from the deployment's name and domain
/// ("h" and 12 hex digits), the same on every host's launcher of the run;
/// otherwise a fresh random one ("r" and 12 hex digits: free by construction,
/// so the default needs no free domain). Throws ConfigError for a malformed id.
void assign_run_id(Deployment& d, const Overrides& overrides);

/// `--scenario S --policy P --noise R --seed N --duration T` from the `run:`
/// block, each only if given; empty without a `run:` block.
[[nodiscard]] std::vector<std::string> run_arguments(const Deployment& d);

/// With security on, checks that every process's identity directory exists;
/// throws ConfigError ("FILE:LINE:0: security.dir: ... (create it with `fbsched
/// security init DIR DEPLOYMENT`)"). No-op when security is off.
void check_security(const Deployment& d);

/// The full argv of a process: executable, args, then the run arguments if
/// run_args is on (each one the process's own args do not already give), then
/// `--dds-vendor V --dds-domain N --id NAME` (the resolved vendor and domain) if
/// fbsched_args is on, and then `--run-id ID` if the deployment has a run id; an
/// executor component is also given `--scheduler-id A,B` naming the deployment's
/// scheduler processes (unless its args name them), so it obeys only those.
[[nodiscard]] std::vector<std::string> command_line(const Deployment& d, const ProcessSpec& p);

/// Log file of a process: `<out>/logs/<name>.log`.
[[nodiscard]] std::filesystem::path log_file(const Deployment& d, const ProcessSpec& p);

/// Quotes a word for a POSIX shell, only if it needs it (for --dry-run output).
[[nodiscard]] std::string shell_quote(const std::string& word);

}  // namespace fbsched::launch
