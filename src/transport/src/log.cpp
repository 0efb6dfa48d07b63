// SPDX-License-Identifier: Apache-2.0
#include <fbsched/transport/backend.hpp>
#include <fbsched/transport/transport.hpp>
#include <iostream>

namespace fbsched::transport {
namespace detail {
namespace {
std::function<void(std::string_view)>& log_sink() {
  static std::function<void(std::string_view)> sink;
  return sink;
}
}  // namespace

void log(std::string_view line) {
  if (log_sink()) {
    log_sink()(line);
  } else {
    std::cerr << "[fbsched.transport] " << line << '\n';
  }
}
}  // namespace detail

void set_log_sink(std::function<void(std::string_view)> sink) {
  detail::log_sink() = std::move(sink);
}

}  // namespace fbsched::transport
