// fbsched-plant: the plant simulator component (docs/deploy.md).
#include "fbsched/component/plant.hpp"

namespace {
constexpr const char* kUsage =
    R"(usage: fbsched-plant --scenario FILE [--policy P] [--noise R] [--seed N]
                     [--keep-running] [--no-logger] [--start-timeout S]
                     [--mode lockstep|realtime] [--rate HZ] [--qos PROFILE]
                     [--dds-vendor V] [--dds-domain N] [--qos-file F] [--id NAME]
)";

int body(const std::vector<std::string>& argv) {
  using namespace fbsched::component;
  const auto names = component_options({"--start-timeout", "--mode", "--rate", "--qos"});
  const Args a(argv, names, {"--keep-running", "--no-logger"});
  if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional()[0] + "'");
  PlantOptions o;
  o.run = run_options(a);
  o.exit_after_run = !a.has("--keep-running");
  o.require_logger = !a.has("--no-logger");
  o.start_timeout = a.number("--start-timeout", 0.1, 86400).value_or(o.start_timeout);
  const std::string mode = a.get("--mode").value_or("lockstep");
  if (mode != "lockstep" && mode != "realtime")
    throw UsageError("--mode must be 'lockstep' or 'realtime', got '" + mode + "'");
  o.realtime = mode == "realtime";
  o.rate = a.number("--rate", 1.0, 100000.0).value_or(o.rate);
  o.qos = a.get("--qos").value_or(o.qos);
  const std::string id = a.get("--id").value_or("plant");
  auto participant = make_participant(a, id);
  return o.realtime ? run_realtime_plant(o, participant, id) : run_plant(o, participant, id);
}
}  // namespace

int main(int argc, char** argv) {
  return fbsched::component::guarded_main("fbsched-plant", kUsage, argc, argv, body);
}
