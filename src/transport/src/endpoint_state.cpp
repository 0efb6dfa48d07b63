// SPDX-License-Identifier: Apache-2.0
#include <chrono>
#include <fbsched/transport/backend.hpp>

namespace fbsched::transport::detail {

EndpointState::EndpointState(std::string topic, bool writer_side, EventHandler on_event,
                             std::function<void()> on_data)
    : topic_(std::move(topic)),
      writer_side_(writer_side),
      on_event_(std::move(on_event)),
      on_data_(std::move(on_data)) {}

void EndpointState::raise(StatusEvent event) {
  event.topic = topic_;
  event.writer_side = writer_side_;
  if (event.kind == EventKind::matched || event.kind == EventKind::unmatched) {
    {
      std::lock_guard lock(mutex_);
      matched_.store(event.current_count);
    }
    changed_.notify_all();
  }
  if (on_event_) on_event_(event);
}

void EndpointState::data_available() {
  if (on_data_) on_data_();
}

bool EndpointState::wait_matched(std::int32_t at_least, Duration timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return matched_.load() >= at_least; });
}

}  // namespace fbsched::transport::detail
