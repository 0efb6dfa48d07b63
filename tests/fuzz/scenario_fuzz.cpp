// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the scenario parser (config::parse_scenario) and the run-size
// limits. Any input must give a Scenario within config::Limits or a ConfigError;
// any other exception, a crash, a hang or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fbsched/config/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fbsched::config::Limits;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // A base directory that does not exist: relative table/design paths stay unread.
    const auto sc = fbsched::config::parse_scenario(text, "fuzz.yaml", "/nonexistent");
    // What parsing promises: every value that sizes the run is within its limit.
    if (!(sc.duration > 0.0 && sc.duration <= Limits::max_duration)) std::abort();
    if (!(sc.sample_period >= Limits::min_sample_period && sc.window >= Limits::min_window))
      std::abort();
    if (sc.tasks.empty() || sc.tasks.size() > Limits::max_tasks) std::abort();
    if (sc.name.size() > Limits::max_scenario_name) std::abort();
    for (const auto& t : sc.tasks)
      if (!(t.period >= Limits::min_period && t.period <= Limits::max_period) ||
          t.name.size() > Limits::max_name)
        std::abort();
    if (!fbsched::config::run_size_problem(sc).empty()) std::abort();
  } catch (const fbsched::config::ConfigError& e) {
    // A message names the problem in one short line.
    const std::string what = e.what();
    if (what.size() > 3000 || what.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
