// fbsched-scheduler: the feedback scheduler as an independent process (docs/deploy.md).
#include "fbsched/component/scheduler.hpp"

namespace {
constexpr const char* kUsage =
    R"(usage: fbsched-scheduler --scenario FILE [--policy P] [--noise R] [--seed N]
                         [--max-decisions N]
                         [--dds-vendor V] [--dds-domain N] [--qos-file F] [--id NAME]
)";

int body(const std::vector<std::string>& argv) {
  using namespace fbsched::component;
  const auto names = component_options({"--max-decisions"});
  const Args a(argv, names, {});
  if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional()[0] + "'");
  SchedulerOptions o;
  o.run = run_options(a);
  o.max_decisions = a.uint("--max-decisions").value_or(0);
  const std::string id = a.get("--id").value_or("scheduler");
  auto participant = make_participant(a, id);
  return run_scheduler(o, participant, id);
}
}  // namespace

int main(int argc, char** argv) {
  return fbsched::component::guarded_main("fbsched-scheduler", kUsage, argc, argv, body);
}
