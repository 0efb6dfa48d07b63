// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the components' mains share: the run options every component of a
// deployment is given alike, the transport options, each node's options
// from the command line, and running nodes on a runtime with the signals
// wired to its stop. Exit codes are decided here and nowhere below:
// 0 completed, 1 failed, 2 usage error, 130 stopped.

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/component/args.hpp"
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

/// The options of one component: the run and transport options plus its own.
[[nodiscard]] Args component_args(const std::vector<std::string>& argv,
                                  std::initializer_list<const char*> options,
                                  std::initializer_list<const char*> flags = {});
[[nodiscard]] RunOptions run_options(const Args& a);
/// A participant from --dds-vendor, --dds-domain, --qos-file (see transport::participant_options).
[[nodiscard]] transport::Participant make_participant(const Args& a, const std::string& name);

[[nodiscard]] nodes::ExecutorOptions executor_options(const Args& a);
[[nodiscard]] nodes::PlantOptions plant_options(const Args& a);
[[nodiscard]] nodes::SchedulerOptions scheduler_options(const Args& a);
[[nodiscard]] nodes::LoggerOptions logger_options(const Args& a);

/// Runs `nodes` on one runtime until they end; SIGINT and SIGTERM stop it.
/// Prints a failed node's error on stderr. Returns the exit code.
int run_nodes(const char* program, transport::Participant& participant,
              std::initializer_list<node::Node*> nodes);

/// Runs a component's main: `--help`, then `body`, mapping exceptions to exit
/// codes with a one-line message on stderr (2 usage, 1 failure).
int guarded_main(const char* program, const char* usage, int argc, char** argv,
                 int (*body)(const std::vector<std::string>& args));

}  // namespace fbsched::component
