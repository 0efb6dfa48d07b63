// fbsched-executor: the control-task executor with its virtual CPU (docs/deploy.md).
#include "fbsched/component/executor.hpp"
#include "fbsched/component/realtime.hpp"

namespace {
constexpr const char* kUsage =
    R"(usage: fbsched-executor --scenario FILE [--policy P] [--noise R] [--seed N]
                        [--executor-id N] [--scheduler-timeout S] [--plant-timeout S]
                        [--peer-timeout S] [--speed X] [--no-logger]
       fbsched-executor --mode realtime --scenario FILE [--scenarios A,B,...] [--executors N]
                        [--executor-id FIRST] [--speed X] [--step S] [--plant local|dds]
                        [--plant-qos PROFILE] [--out DIR] [--duration S] [--peer-timeout S]
                        [--dds-vendor V] [--dds-domain N] [--qos-file F] [--id NAME]
)";

int body(const std::vector<std::string>& argv) {
  using namespace fbsched::component;
  const auto names = component_options(
      {"--executor-id", "--scheduler-timeout", "--plant-timeout", "--peer-timeout", "--speed",
       "--mode", "--executors", "--scenarios", "--plant", "--plant-qos", "--out", "--step"});
  const Args a(argv, names, {"--no-logger"});
  if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional()[0] + "'");
  const std::string mode = a.get("--mode").value_or("lockstep");
  if (mode == "realtime") {
    RealtimeOptions o;
    o.run = run_options(a);
    if (auto s = a.get("--scenarios"))
      for (const auto& f : split_list(*s)) o.scenarios.emplace_back(f);
    o.first_id =
        static_cast<std::uint32_t>(a.uint("--executor-id", UINT32_MAX).value_or(o.first_id));
    o.executors = static_cast<std::uint32_t>(a.uint("--executors", 100000).value_or(o.executors));
    o.speed = a.number("--speed", 1e-3, 1e3).value_or(o.speed);
    o.step = a.number("--step", 1e-4, 1.0).value_or(o.step);
    o.plant = a.get("--plant").value_or(o.plant);
    o.plant_qos = a.get("--plant-qos").value_or(o.plant_qos);
    o.out = a.get("--out").value_or("");
    o.peer_timeout = a.number("--peer-timeout", 0.0, 3600).value_or(o.peer_timeout);
    const std::string id = a.get("--id").value_or("executor");
    auto participant = make_participant(a, id);
    return run_realtime_executor(o, participant, id);
  }
  if (mode != "lockstep")
    throw UsageError("--mode must be 'lockstep' or 'realtime', got '" + mode + "'");
  ExecutorOptions o;
  o.run = run_options(a);
  o.executor_id =
      static_cast<std::uint32_t>(a.uint("--executor-id", UINT32_MAX).value_or(o.executor_id));
  o.scheduler_timeout = a.number("--scheduler-timeout", 0.0, 3600).value_or(o.scheduler_timeout);
  o.plant_timeout = a.number("--plant-timeout", 0.001, 3600).value_or(o.plant_timeout);
  o.peer_timeout = a.number("--peer-timeout", 0.001, 3600).value_or(o.peer_timeout);
  o.speed = a.number("--speed", 0.0, 1e6).value_or(o.speed);
  o.require_logger = !a.has("--no-logger");
  const std::string id = a.get("--id").value_or("executor");
  auto participant = make_participant(a, id);
  return run_executor(o, participant, id);
}
}  // namespace

int main(int argc, char** argv) {
  return fbsched::component::guarded_main("fbsched-executor", kUsage, argc, argv, body);
}
