// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the QoS profile parser (transport::QosLibrary::parse). Any
// input gives a library or a TransportError.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "fbsched/transport/error.hpp"
#include "fbsched/transport/qos.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto lib = fbsched::transport::QosLibrary::parse(text, "fuzz.yaml");
    for (const auto& name : lib->profile_names()) (void)lib->profile(name);
  } catch (const fbsched::transport::TransportError& e) {
    if (std::string_view(e.what()).size() > 3000) std::abort();
  }
  return 0;
}
