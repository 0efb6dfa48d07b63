// SPDX-License-Identifier: Apache-2.0
#pragma once
// The interface a DDS backend implements (src/transport/<vendor>/). Users of
// the transport never need this header; Participant, Writer and Reader wrap it.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <fbsched/transport/error.hpp>
#include <fbsched/transport/events.hpp>
#include <fbsched/transport/qos.hpp>
#include <fbsched/transport/topics.hpp>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace fbsched::transport {

enum class InstanceState { alive, disposed, no_writers };

struct SampleInfo {
  /// false: the sample only reports an instance state change; data is default.
  bool valid_data = true;
  InstanceState instance_state = InstanceState::alive;
  std::int64_t source_timestamp_ns = 0;  ///< writer's clock, ns since the epoch
};

template <class T>
struct Sample {
  T data;
  SampleInfo info;
};

namespace detail {

/// What the front end and a backend's listener share about one endpoint.
/// Thread-safe: listeners call raise()/data_available() from vendor threads.
class EndpointState {
 public:
  EndpointState(std::string topic, bool writer_side, EventHandler on_event,
                std::function<void()> on_data);
  /// Records matched counts, then forwards to the user's handler.
  void raise(StatusEvent event);
  void data_available();
  [[nodiscard]] std::int32_t matched() const noexcept { return matched_.load(); }
  [[nodiscard]] bool wait_matched(std::int32_t at_least, Duration timeout) const;
  [[nodiscard]] const std::string& topic() const noexcept { return topic_; }
  [[nodiscard]] bool writer_side() const noexcept { return writer_side_; }

 private:
  std::string topic_;
  bool writer_side_;
  EventHandler on_event_;
  std::function<void()> on_data_;
  std::atomic<std::int32_t> matched_{0};
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
};

/// Receives taken samples: next() returns where to convert the next one into
/// (a pointer to the domain struct of the endpoint's type).
class SampleSink {
 public:
  virtual void* next(const SampleInfo& info) = 0;
  /// Drops the sample last returned by next() (it failed validation).
  virtual void discard_last() = 0;

 protected:
  ~SampleSink() = default;
};

class WriterImpl {
 public:
  virtual ~WriterImpl() = default;
  /// `sample` points to the domain struct of the endpoint's TypeId.
  virtual Status write(const void* sample) = 0;
  /// `sample` may be moved from; by default it is copied like write().
  virtual Status write_owned(void* sample) { return write(sample); }
  virtual Status dispose(const void* sample) = 0;
  /// Blocks until every matched reliable reader acknowledged every sample.
  virtual Status wait_for_acknowledgments(Duration timeout) = 0;
};

class ReaderImpl {
 public:
  virtual ~ReaderImpl() = default;
  /// Takes up to `max` samples. Samples over an IDL bound are dropped and
  /// reported as sample_rejected.
  virtual std::size_t take(SampleSink& sink, std::size_t max) = 0;
  /// True once a sample is waiting, false on timeout.
  virtual bool wait_for_data(Duration timeout) = 0;
};

/// How to copy, move and key a domain struct without knowing its type: what
/// a backend that carries the structs themselves (inproc) needs.
struct TypeOps {
  void* (*clone)(const void* sample);
  /// Copy-assigns `from` into an existing object (recycling it).
  void (*copy_into)(const void* from, void* to);
  /// Move-assigns `from` into an existing object.
  void (*move_assign)(void* from, void* to);
  void (*move_into)(void* from, void* to);
  void (*destroy)(void* sample) noexcept;
  /// The instance a sample belongs to (its key fields, hashed).
  std::uint64_t (*key)(const void* sample);
};

/// Key fields by name: executor_id (+ loop_id) or component_id, as in the IDL.
template <class T>
std::uint64_t instance_key(const T& s) {
  std::uint64_t k = 0;
  if constexpr (requires { s.executor_id; }) k = s.executor_id;
  if constexpr (requires { s.loop_id; }) k = (k << 32) | s.loop_id;
  if constexpr (requires { s.component_id; }) k = std::hash<std::string>{}(s.component_id);
  return k;
}

template <class T>
inline constexpr TypeOps type_ops{
    [](const void* s) -> void* { return new T(*static_cast<const T*>(s)); },
    [](const void* from, void* to) { *static_cast<T*>(to) = *static_cast<const T*>(from); },
    [](void* from, void* to) { *static_cast<T*>(to) = std::move(*static_cast<T*>(from)); },
    [](void* from, void* to) { *static_cast<T*>(to) = std::move(*static_cast<T*>(from)); },
    [](void* s) noexcept { delete static_cast<T*>(s); },
    [](const void* s) { return instance_key(*static_cast<const T*>(s)); }};

struct EndpointSpec {
  TypeId type;
  std::string_view type_name;  ///< "fbsched::msg::X", identical for every vendor
  std::string topic;
  QosProfile qos;
  std::shared_ptr<EndpointState> state;
  const TypeOps* ops = nullptr;
};

class ParticipantImpl {
 public:
  virtual ~ParticipantImpl() = default;
  /// Both throw TransportError.
  virtual std::unique_ptr<WriterImpl> create_writer(const EndpointSpec& spec) = 0;
  virtual std::unique_ptr<ReaderImpl> create_reader(const EndpointSpec& spec) = 0;
};

struct ParticipantSpec {
  std::uint32_t domain_id = 0;
  std::string name;
  /// The DDS partition of every endpoint of the participant; empty: the default partition.
  std::string partition;
};

class Backend {
 public:
  virtual ~Backend() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// Applies fbsched's loopback configuration unless the vendor's own
  /// configuration variable is set. Throws TransportError.
  virtual std::unique_ptr<ParticipantImpl> create_participant(const ParticipantSpec& spec) = 0;
};

/// The backends built into this binary, by name. Filled once, on first use,
/// by the registration functions of the backends CMake enabled.
class BackendRegistry {
 public:
  static BackendRegistry& instance();
  // Inline: backends call it, and they link before this library's objects.
  void add(std::unique_ptr<Backend> backend) { backends_.push_back(std::move(backend)); }
  [[nodiscard]] Backend* find(std::string_view name) const;
  [[nodiscard]] std::vector<std::string> names() const;

 private:
  BackendRegistry() = default;
  std::vector<std::unique_ptr<Backend>> backends_;
};

/// Logs one line (to stderr unless a sink is installed with set_log_sink).
void log(std::string_view line);

}  // namespace detail
}  // namespace fbsched::transport
