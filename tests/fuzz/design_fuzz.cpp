// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: FLL and FIS loading (fuzzy::Design::from_fll / from_fis, with
// fuzzylite's importers and fbsched's checks). The first byte picks the format.
// A design that loads is also evaluated once, as the online policy would.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fbsched/fuzzy/design.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool fis = (data[0] & 1) != 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    auto d = fis ? fbsched::fuzzy::Design::from_fis(text, "fuzz.fis")
                 : fbsched::fuzzy::Design::from_fll(text, "fuzz.fll");
    (void)d.evaluate(0.1, -0.05);
  } catch (const fbsched::fuzzy::DesignError&) {
  }
  return 0;
}
