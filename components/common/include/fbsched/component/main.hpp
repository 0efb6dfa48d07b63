// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the components' mains share: the run options every component of a
// deployment is given alike, the transport options, each node's options
// from the command line, and running nodes on a runtime with the signals
// wired to its stop. Exit codes are decided here and nowhere below:
// 0 completed, 1 failed, 2 usage error, 130 stopped.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/component/cli.hpp"
#include "fbsched/config/scenario.hpp"
#include "fbsched/node/node.hpp"
#include "fbsched/nodes/executor.hpp"
#include "fbsched/nodes/logger.hpp"
#include "fbsched/nodes/plant.hpp"
#include "fbsched/nodes/scheduler.hpp"
#include "fbsched/transport/transport.hpp"

namespace fbsched::component {

/// The options that decide a run's numbers. Every component of a deployment
/// is given the same ones, so the plant, executor, scheduler and logger agree.
struct RunOptions {
  std::filesystem::path scenario;
  config::RunOverrides overrides;
  /// Scenario `file` (default: `scenario`) with the overrides applied. Throws config::ConfigError.
  [[nodiscard]] config::Scenario load(const std::filesystem::path& file = {}) const;
};

/// A component's command line: `program`, described by `description`, with
/// the run options (--scenario, --policy, --noise, --seed, --duration) and the
/// transport options (--dds-vendor, --dds-domain, --qos-file, --id).
[[nodiscard]] Cli component_cli(const std::string& program, const std::string& description);
[[nodiscard]] RunOptions run_options(const Cli& a);
/// A participant from --dds-vendor, --dds-domain, --qos-file, --run-id (see
/// transport::participant_options).
[[nodiscard]] transport::Participant make_participant(const Cli& a, const std::string& name);

/// Each node's own options: declare them on a component's Cli, read them after parsing.
void add_executor_options(Cli& cli);
void add_plant_options(Cli& cli);
void add_scheduler_options(Cli& cli);
void add_logger_options(Cli& cli);
[[nodiscard]] nodes::ExecutorOptions executor_options(const Cli& a);
[[nodiscard]] nodes::PlantOptions plant_options(const Cli& a);
[[nodiscard]] nodes::SchedulerOptions scheduler_options(const Cli& a);
[[nodiscard]] nodes::LoggerOptions logger_options(const Cli& a);

/// Runs `nodes` on one runtime until they end; SIGINT and SIGTERM stop it.
/// Prints a failed node's error on stderr. Returns the exit code.
int run_nodes(const char* program, transport::Participant& participant,
              std::initializer_list<node::Node*> nodes);

/// Runs a component's main: parses argv (--help, --version, usage errors),
/// wires SIGINT and SIGTERM to the runtime's stop, then runs `body`. An
/// exception is a one-line message on stderr and exit 2 (usage) or 1 (with an
/// `@status failed` line on stdout for the launcher).
int guarded_main(Cli& cli, int argc, char** argv, const std::function<int()>& body);

}  // namespace fbsched::component
