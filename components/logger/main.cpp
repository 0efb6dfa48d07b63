// fbsched-logger: writes a distributed run's traces and summary (docs/deploy.md).
#include "fbsched/component/logger.hpp"

namespace {
constexpr const char* kUsage =
    R"(usage: fbsched-logger --scenario FILE --out DIR [--policy P] [--noise R] [--seed N]
                      [--executor-id N] [--drain-timeout S] [--start-timeout S]
                      [--dds-vendor V] [--dds-domain N] [--qos-file F] [--id NAME]
)";

int body(const std::vector<std::string>& argv) {
  using namespace fbsched::component;
  const auto names =
      component_options({"--out", "--executor-id", "--drain-timeout", "--start-timeout"});
  const Args a(argv, names, {});
  if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional()[0] + "'");
  LoggerOptions o;
  o.run = run_options(a);
  const auto out = a.get("--out");
  if (!out) throw UsageError("--out is required");
  o.out = *out;
  o.executor_id =
      static_cast<std::uint32_t>(a.uint("--executor-id", UINT32_MAX).value_or(o.executor_id));
  o.drain_timeout = a.number("--drain-timeout", 0.001, 3600).value_or(o.drain_timeout);
  o.start_timeout = a.number("--start-timeout", 0.001, 86400).value_or(o.start_timeout);
  const std::string id = a.get("--id").value_or("logger");
  auto participant = make_participant(a, id);
  return run_logger(o, participant, id);
}
}  // namespace

int main(int argc, char** argv) {
  return fbsched::component::guarded_main("fbsched-logger", kUsage, argc, argv, body);
}
