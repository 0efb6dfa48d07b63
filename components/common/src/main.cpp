// SPDX-License-Identifier: Apache-2.0
#include "fbsched/component/main.hpp"

#include <csignal>
#include <cstdio>
#include <iostream>

#include "fbsched/node/runtime.hpp"
#include "fbsched/version.hpp"

namespace fbsched::component {
namespace {

// The one process-wide hook a signal handler may touch: the running runtime.
std::atomic<node::NodeRuntime*> g_runtime{nullptr};
std::atomic<bool> g_stop_early{false};

extern "C" void on_signal(int) {
  if (auto* r = g_runtime.load()) r->stop();
  g_stop_early.store(true);
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A launcher that goes away closes our stdout: do not die of SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
}

const std::vector<std::string> kRunOptions{"--scenario", "--policy", "--noise", "--seed",
                                           "--duration"};
const std::vector<std::string> kTransportOptions{"--dds-vendor", "--dds-domain", "--qos-file",
                                                 "--id"};
}  // namespace

config::Scenario RunOptions::load(const std::filesystem::path& file) const {
  config::Scenario sc = config::load_scenario(file.empty() ? scenario : file);
  config::apply(sc, overrides);
  return sc;
}

Args component_args(const std::vector<std::string>& argv,
                    std::initializer_list<const char*> options,
                    std::initializer_list<const char*> flags) {
  auto names = kRunOptions;
  names.insert(names.end(), kTransportOptions.begin(), kTransportOptions.end());
  names.insert(names.end(), options.begin(), options.end());
  Args a(argv, names, std::vector<std::string>(flags.begin(), flags.end()));
  if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional()[0] + "'");
  return a;
}

RunOptions run_options(const Args& a) {
  RunOptions o;
  const auto s = a.get("--scenario");
  if (!s) throw UsageError("--scenario is required");
  o.scenario = *s;
  o.overrides.policy = a.get("--policy");
  o.overrides.noise = a.number("--noise", 0.0, 1.0);
  o.overrides.seed = a.uint("--seed");
  o.overrides.duration = a.number("--duration", 1e-3, 1e6);
  return o;
}

transport::Participant make_participant(const Args& a, const std::string& name) {
  std::vector<std::string> targs;
  for (const char* k : {"--dds-vendor", "--dds-domain", "--qos-file"})
    if (auto v = a.get(k)) {
      targs.emplace_back(k);
      targs.push_back(*v);
    }
  const auto t = transport::extract_transport_args(targs);
  return transport::Participant(transport::participant_options(t, std::nullopt, name));
}

nodes::ExecutorOptions executor_options(const Args& a) {
  nodes::ExecutorOptions o;
  o.id = a.get("--id").value_or(o.id);
  const std::string mode = a.get("--mode").value_or("lockstep");
  if (mode != "lockstep" && mode != "realtime")
    throw UsageError("--mode must be 'lockstep' or 'realtime', got '" + mode + "'");
  o.time = mode == "realtime" ? nodes::TimeModel::realtime : nodes::TimeModel::lockstep;
  o.first_id = static_cast<std::uint32_t>(a.uint("--executor-id", UINT32_MAX).value_or(o.first_id));
  o.executors = static_cast<std::uint32_t>(a.uint("--executors", 100000).value_or(o.executors));
  if (o.time == nodes::TimeModel::realtime) {
    o.speed = a.number("--speed", 1e-3, 1e3).value_or(1.0);
    o.plant = a.get("--plant").value_or("local");
    o.peer_timeout = a.number("--peer-timeout", 0.0, 3600).value_or(o.peer_timeout);
  } else {
    o.speed = a.number("--speed", 0.0, 1e6).value_or(0.0);
    o.plant = a.get("--plant").value_or("dds");
    o.peer_timeout = a.number("--peer-timeout", 0.001, 3600).value_or(o.peer_timeout);
  }
  if (o.executors == 0) throw UsageError("--executors must be at least 1");
  if (o.plant != "local" && o.plant != "dds") throw UsageError("--plant must be 'local' or 'dds'");
  if (o.plant == "dds" && o.executors != 1)
    throw UsageError("--plant dds supports one executor per process");
  o.step = a.number("--step", 1e-4, 1.0).value_or(o.step);
  o.plant_qos = a.get("--plant-qos").value_or(o.plant_qos);
  o.out = a.get("--out").value_or("");
  o.scheduler_timeout = a.number("--scheduler-timeout", 0.0, 3600).value_or(o.scheduler_timeout);
  o.plant_timeout = a.number("--plant-timeout", 0.001, 3600).value_or(o.plant_timeout);
  o.require_logger = !a.has("--no-logger");
  return o;
}

nodes::PlantOptions plant_options(const Args& a) {
  nodes::PlantOptions o;
  o.id = a.get("--id").value_or(o.id);
  o.exit_after_run = !a.has("--keep-running");
  o.require_logger = !a.has("--no-logger");
  o.start_timeout = a.number("--start-timeout", 0.1, 86400).value_or(o.start_timeout);
  const std::string mode = a.get("--mode").value_or("lockstep");
  if (mode != "lockstep" && mode != "realtime")
    throw UsageError("--mode must be 'lockstep' or 'realtime', got '" + mode + "'");
  o.realtime = mode == "realtime";
  o.rate = a.number("--rate", 1.0, 100000.0).value_or(o.rate);
  o.qos = a.get("--qos").value_or(o.qos);
  return o;
}

nodes::SchedulerOptions scheduler_options(const Args& a) {
  nodes::SchedulerOptions o;
  o.id = a.get("--id").value_or(o.id);
  o.max_decisions = a.uint("--max-decisions").value_or(0);
  return o;
}

nodes::LoggerOptions logger_options(const Args& a) {
  nodes::LoggerOptions o;
  o.id = a.get("--id").value_or(o.id);
  const auto out = a.get("--out");
  if (!out) throw UsageError("--out is required");
  o.out = *out;
  o.executor_id =
      static_cast<std::uint32_t>(a.uint("--executor-id", UINT32_MAX).value_or(o.executor_id));
  o.drain_timeout = a.number("--drain-timeout", 0.001, 3600).value_or(o.drain_timeout);
  o.start_timeout = a.number("--start-timeout", 0.001, 86400).value_or(o.start_timeout);
  return o;
}

int run_nodes(const char* program, transport::Participant& participant,
              std::initializer_list<node::Node*> nodes) {
  node::NodeRuntime runtime(participant);
  for (auto* n : nodes) runtime.add(*n);
  g_runtime.store(&runtime);
  if (g_stop_early.load()) runtime.stop();  // a signal before the runtime existed
  const auto report = runtime.run();
  g_runtime.store(nullptr);
  for (const auto& n : report.nodes)
    if (n.outcome == node::NodeOutcome::failed) std::cerr << program << ": " << n.message << "\n";
  if (report.any_failed()) return 1;
  if (report.any_stopped()) return 130;
  return 0;
}

int guarded_main(const char* program, const char* usage, int argc, char** argv,
                 int (*body)(const std::vector<std::string>& args)) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args)
    if (a == "--version") {
      std::cout << fbsched::version_text(program);
      return 0;
    }
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      return 0;
    }
  try {
    install_stop_handlers();
    return body(args);
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << "\n" << usage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    std::printf("@status failed 0 %s\n", e.what());
    std::fflush(stdout);
    return 1;
  }
}

}  // namespace fbsched::component
