// SPDX-License-Identifier: Apache-2.0
#include "fbsched/component/main.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "fbsched/node/runtime.hpp"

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

}  // namespace

config::Scenario RunOptions::load(const std::filesystem::path& file) const {
  config::Scenario sc = config::load_scenario(file.empty() ? scenario : file);
  config::apply(sc, overrides);
  return sc;
}

Cli component_cli(const std::string& program, const std::string& description) {
  Cli cli(program, description);
  cli.option("--scenario", "FILE", "scenario file (YAML; required to run)")
      .option("--policy", "NAME", "scheduling policy, replaces the scenario's scheduler.policy")
      .option("--policy-plugin", "FILE",
              "policy plug-in (shared library, docs/plugins.md): the run uses its policy unless "
              "--policy names another")
      .option("--noise", "R", "utilisation noise r in [0, 1], replaces the scenario's noise")
      .option("--seed", "N", "random seed, replaces the scenario's seed")
      .option("--duration", "S", "simulated seconds, replaces the scenario's duration")
      .option("--dds-vendor", "V",
              "DDS vendor: fastdds | cyclonedds (before FBSCHED_DDS_VENDOR and the build default)")
      .option("--dds-domain", "N", "DDS domain id 0..232 (before FBSCHED_DDS_DOMAIN; default 0)")
      .option("--qos-file", "FILE", "QoS profiles (YAML; before FBSCHED_QOS_FILE, then built-in)")
      .option("--run-id", "ID",
              "the run this process belongs to: every DDS endpoint in its partition (before "
              "FBSCHED_RUN_ID; fbsched-launch passes it)")
      .option("--id", "NAME", "this process's name in status and logs");
  return cli;
}

RunOptions run_options(const Cli& a) {
  RunOptions o;
  const auto s = a.get("--scenario");
  if (!s) throw UsageError("--scenario is required");
  o.scenario = *s;
  o.overrides.policy = a.get("--policy");
  if (auto p = a.get("--policy-plugin")) o.overrides.policy_plugin = *p;
  o.overrides.noise = a.number("--noise", 0.0, 1.0);
  o.overrides.seed = a.uint("--seed");
  o.overrides.duration = a.number("--duration", 1e-3, config::Limits::max_duration);
  return o;
}

transport::Participant make_participant(const Cli& a, const std::string& name) {
  std::vector<std::string> targs;
  for (const char* k : {"--dds-vendor", "--dds-domain", "--qos-file", "--run-id"})
    if (auto v = a.get(k)) {
      targs.emplace_back(k);
      targs.push_back(*v);
    }
  const auto t = transport::extract_transport_args(targs);
  return transport::Participant(transport::participant_options(t, std::nullopt, name));
}

void add_executor_options(Cli& cli) {
  cli.option("--mode", "lockstep|realtime",
             "lockstep: one step per scheduler command (default); realtime: paced by the clock")
      .option("--executor-id", "N", "executor id (realtime: the first of --executors; default 1)")
      .option("--executors", "N", "realtime: executors in this process, a fleet (default 1)")
      .option("--scenarios", "A,B,...",
              "realtime: one scenario file per executor, in turn (default: --scenario)")
      .option("--speed", "X",
              "virtual seconds per wall second (lockstep: 0 = as fast as the peers, default; "
              "realtime: default 1)")
      .option("--step", "S", "realtime: wall step of the pacer (default 0.001)")
      .option("--plant", "local|dds",
              "the plant: another process over DDS, or in this process (default: dds in lockstep, "
              "local in realtime)")
      .option("--plant-qos", "PROFILE",
              "realtime: QoS profile of the plant's state samples (default sample_realtime)")
      .option("--out", "DIR", "realtime: output directory (per-executor traces, fleet.csv)")
      .option("--scheduler-timeout", "S", "wall wait for each period command (default 1)")
      .option("--on-scheduler-loss", "fallback|wait",
              "lockstep: when the scheduler is known to be gone, fall back at once (default) or "
              "keep waiting --scheduler-timeout for each command (rides out a partition)")
      .option("--fallback-after", "N",
              "realtime: invocations in a row without a command before the fallback (default 5)")
      .option("--scheduler-id", "A,B,...",
              "obey only the schedulers with these ids (fbsched-launch passes the deployment's "
              "schedulers; default: whichever one owns the commands)")
      .option("--plant-timeout", "S", "lockstep: wall wait for each plant answer (default 5)")
      .option("--peer-timeout", "S",
              "wait for the peers at start (default 15; realtime: 0 starts without a scheduler)")
      .option("--max-lag", "S",
              "realtime: the pacer's lag behind the wall clock that makes the run degraded "
              "(default 0.004)")
      .option("--max-staleness", "S",
              "realtime: the age of a plant state a job may use before the run is degraded "
              "(virtual s, default 0.01)")
      .option("--start-lead", "S",
              "realtime with a DDS plant: the run starts this long after it is announced "
              "(default 0.1)")
      .option(
          "--actuation-lead", "S",
          "realtime with a DDS plant: the virtual CPU runs S ahead of the wall clock, so "
          "actuations reach the plant before their instant (virtual s, default 0.002; 0: in step)")
      .option("--rt-priority", "N",
              "realtime: run the pacing thread under SCHED_FIFO at priority N (1-99) with "
              "memory locked, or say why the host refuses (default: the normal scheduler)")
      .option("--wait-for-observers", "N",
              "hold the run start until N outside readers (not the deployment's plants and "
              "loggers) matched fbsched/time_control, for at most --peer-timeout (default 0)")
      .flag("--no-logger", "run without a logger (do not wait for one)");
}

void add_plant_options(Cli& cli) {
  cli.option("--mode", "lockstep|realtime", "lockstep (default) or realtime state samples")
      .option("--start-timeout", "S", "fail if no executor starts a run within S (default 60)")
      .option("--rate", "HZ", "realtime: state samples per wall second (default 1000)")
      .option("--qos", "PROFILE",
              "realtime: QoS profile of the state samples (default sample_realtime)")
      .option("--max-actuation-delay", "S",
              "realtime: an actuation applied later than this after its own time makes the run "
              "degraded (virtual s, default 0.004)")
      .option("--rt-priority", "N",
              "realtime: run the pacing thread under SCHED_FIFO at priority N (1-99) with "
              "memory locked, or say why the host refuses (default: the normal scheduler)")
      .option("--wait-for-observers", "N",
              "lockstep: answer the executor's start-up handshake only once the plant's writers "
              "also matched N outside readers (default 0)")
      .flag("--keep-running", "serve further runs instead of ending after the first")
      .flag("--no-logger", "answer without waiting for a logger");
}

void add_scheduler_options(Cli& cli) {
  cli.option("--max-decisions", "N",
             "stop after answering N utilisation reports (default 0: until stopped)")
      .flag("--standby",
            "a hot standby: decide on every report as the primary does, with a lower ownership "
            "strength, so its commands count only once the primary is gone")
      .option("--strength", "N",
              "ownership strength of the commands (default 100; --standby: 50); the executor "
              "obeys the strongest live scheduler");
}

void add_logger_options(Cli& cli) {
  cli.option("--out", "DIR", "output directory of the traces and summary.json (required)")
      .option("--executor-id", "N", "the executor whose run is recorded (default 1)")
      .option("--drain-timeout", "S",
              "after the run's end, wait for missing trace pieces (default 10)")
      .option("--start-timeout", "S", "wait for a run to start (default 60)");
}

nodes::ExecutorOptions executor_options(const Cli& a) {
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
  const std::string on_loss = a.get("--on-scheduler-loss").value_or("fallback");
  if (on_loss != "fallback" && on_loss != "wait")
    throw UsageError("--on-scheduler-loss must be 'fallback' or 'wait', got '" + on_loss + "'");
  o.wait_through_loss = on_loss == "wait";
  o.fallback_after =
      static_cast<std::uint32_t>(a.uint("--fallback-after", 1000).value_or(o.fallback_after));
  if (o.fallback_after == 0) throw UsageError("--fallback-after must be at least 1");
  o.require_logger = !a.has("--no-logger");
  o.max_lag = a.number("--max-lag", 1e-4, 3600).value_or(o.max_lag);
  o.max_staleness = a.number("--max-staleness", 1e-4, 3600).value_or(o.max_staleness);
  o.start_lead = a.number("--start-lead", 0.0, 60).value_or(o.start_lead);
  o.actuation_lead = a.number("--actuation-lead", 0.0, 1.0).value_or(o.actuation_lead);
  o.rt_priority = static_cast<int>(a.uint("--rt-priority", 99).value_or(0));
  o.observers = static_cast<std::uint32_t>(a.uint("--wait-for-observers", 64).value_or(0));
  for (auto& id : split_list(a.get("--scheduler-id").value_or("")))
    if (!id.empty()) o.bound_schedulers.push_back(std::move(id));
  return o;
}

nodes::PlantOptions plant_options(const Cli& a) {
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
  o.max_actuation_delay =
      a.number("--max-actuation-delay", 1e-4, 3600).value_or(o.max_actuation_delay);
  o.rt_priority = static_cast<int>(a.uint("--rt-priority", 99).value_or(0));
  o.observers = static_cast<std::uint32_t>(a.uint("--wait-for-observers", 64).value_or(0));
  return o;
}

nodes::SchedulerOptions scheduler_options(const Cli& a) {
  nodes::SchedulerOptions o;
  o.id = a.get("--id").value_or(o.id);
  o.max_decisions = a.uint("--max-decisions").value_or(0);
  o.standby = a.has("--standby");
  o.strength = static_cast<std::int32_t>(
      a.uint("--strength", INT32_MAX).value_or(o.standby ? 50 : o.strength));
  return o;
}

nodes::LoggerOptions logger_options(const Cli& a) {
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
  node::RuntimeOptions ro;
  // A benchmark switch (docs/performance.md): FBSCHED_INLINE_STEPS=0 steps every
  // node on the runtime's thread, as before answering inside the listener.
  if (const char* v = std::getenv("FBSCHED_INLINE_STEPS"); v != nullptr && std::string(v) == "0")
    ro.inline_steps = false;
  node::NodeRuntime runtime(participant, ro);
  for (auto* n : nodes) runtime.add(*n);
  g_runtime.store(&runtime);
  if (g_stop_early.load()) runtime.stop();  // a signal before the runtime existed
  const auto report = runtime.run();
  g_runtime.store(nullptr);
  for (const auto& n : report.nodes)
    if (n.outcome == node::NodeOutcome::failed || n.outcome == node::NodeOutcome::degraded ||
        n.outcome == node::NodeOutcome::diverged)
      std::cerr << program << ": " << (n.outcome == node::NodeOutcome::failed ? "" : "result ")
                << (n.outcome == node::NodeOutcome::failed
                        ? ""
                        : std::string(node::to_string(n.outcome)) + ": ")
                << n.message << "\n";
  if (report.any_failed()) return kExitFailed;
  if (report.any_stopped()) return kExitInterrupted;
  if (report.any(node::NodeOutcome::diverged)) return kExitDiverged;
  if (report.any(node::NodeOutcome::degraded)) return kExitDegraded;
  return kExitOk;
}

int guarded_main(Cli& cli, int argc, char** argv, const std::function<int()>& body) {
  if (auto code = cli.parse(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr))
    return *code;
  try {
    install_stop_handlers();
    return body();
  } catch (const UsageError& e) {
    std::cerr << cli.name() << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << cli.name() << ": " << e.what() << "\n";
    std::printf("@status failed 0 %s\n", e.what());
    std::fflush(stdout);
    return kExitFailed;
  }
}

}  // namespace fbsched::component
