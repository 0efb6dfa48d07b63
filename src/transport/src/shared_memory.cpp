// SPDX-License-Identifier: Apache-2.0
#include <cstdlib>
#include <fbsched/transport/error.hpp>
#include <string>

#include "embedded.hpp"

namespace fbsched::transport::detail {

bool shared_memory_requested() {
  const char* v = std::getenv("FBSCHED_DDS_TRANSPORT");
  if (v == nullptr || *v == '\0' || std::string(v) == "udp") return false;
  if (std::string(v) == "shm") return true;
  throw TransportError(std::string("FBSCHED_DDS_TRANSPORT must be 'udp' or 'shm', got '") + v +
                       "'");
}

}  // namespace fbsched::transport::detail
