// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the deployment parser (launch::parse_deployment). Any input
// gives a Deployment or a ConfigError; it looks files up but never starts anything.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fbsched/launch/deployment.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto d =
        fbsched::launch::parse_deployment(text, "fuzz.yaml", "/nonexistent", "/nonexistent/bin");
    if (d.processes.empty()) std::abort();
    (void)fbsched::launch::run_arguments(d);
  } catch (const fbsched::config::ConfigError& e) {
    const std::string what = e.what();
    if (what.size() > 3000 || what.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
