// SPDX-License-Identifier: Apache-2.0
#pragma once
// fbsched's vendor-neutral publish/subscribe API.
//
//   auto opts = transport::participant_options(args, deployment_vendor, "executor-1");
//   transport::Participant participant(opts);
//   auto reports = participant.create_writer<msg::UtilisationReport>(
//       transport::topics::utilisation_report);
//   auto commands = participant.create_reader<msg::PeriodCommand>(
//       transport::topics::period_command, {.on_event = log_event});
//
// Thread safety: a Participant, Writer or Reader may be used from several
// threads; calls on one Writer (or Reader) are serialised internally.
// Set-up throws TransportError; write/take report errors as values.

#include <cstdint>
#include <fbsched/transport/backend.hpp>
#include <fbsched/transport/error.hpp>
#include <fbsched/transport/events.hpp>
#include <fbsched/transport/qos.hpp>
#include <fbsched/transport/topics.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fbsched::transport {

struct WriterOptions {
  EventHandler on_event{};  ///< optional; called on a middleware thread
};

struct ReaderOptions {
  EventHandler on_event{};                    ///< optional; middleware thread
  std::function<void()> on_data_available{};  ///< optional; middleware thread, must not block
};

template <Message T>
class Writer {
 public:
  /// Publishes one sample. Errors: bound_exceeded (nothing sent), timeout
  /// (reliable history full for longer than max_blocking), middleware.
  /// Blocks at most QosProfile::max_blocking. Allocates only for conversion.
  Status write(const T& sample) { return impl_->write(&sample); }
  /// The same, but the sample may be moved from (the in-process backend hands
  /// it to its last reader instead of copying it).
  Status write(T&& sample) { return impl_->write_owned(&sample); }
  /// Disposes the instance whose key fields `sample` carries.
  Status dispose(const T& sample) { return impl_->dispose(&sample); }
  /// Blocks until every matched reliable reader has acknowledged every
  /// sample written so far, or `timeout` passes (Errc::timeout). Call it
  /// before destroying a writer whose last samples must arrive.
  Status wait_for_acknowledgments(Duration timeout) {
    return impl_->wait_for_acknowledgments(timeout);
  }
  /// Remote readers matched now.
  [[nodiscard]] std::int32_t matched_count() const noexcept { return state_->matched(); }
  /// Blocks until at least `n` readers matched; false on timeout.
  [[nodiscard]] bool wait_for_matched(std::int32_t n, Duration timeout) const {
    return state_->wait_matched(n, timeout);
  }
  [[nodiscard]] const std::string& topic() const noexcept { return state_->topic(); }

 private:
  friend class Participant;
  Writer(std::shared_ptr<detail::ParticipantImpl> participant,
         std::shared_ptr<detail::EndpointState> state, std::unique_ptr<detail::WriterImpl> impl)
      : participant_(std::move(participant)), state_(std::move(state)), impl_(std::move(impl)) {}
  // Declaration order is destruction order in reverse: the endpoint goes first.
  std::shared_ptr<detail::ParticipantImpl> participant_;
  std::shared_ptr<detail::EndpointState> state_;
  std::unique_ptr<detail::WriterImpl> impl_;
};

template <Message T>
class Reader {
 public:
  /// Appends up to `max` samples to `out` and returns how many. Never blocks.
  std::size_t take(std::vector<Sample<T>>& out, std::size_t max = 256) {
    // Final, on the stack and never deleted through a SampleSink*: no virtual destructor.
    struct Sink final : detail::SampleSink {  // NOLINT(cppcoreguidelines-virtual-class-destructor)
      std::vector<Sample<T>>* out;
      void* next(const SampleInfo& info) override {
        auto& s = out->emplace_back();  // constructed in place: no temporary to move
        s.info = info;
        return &s.data;
      }
      void discard_last() override { out->pop_back(); }
    } sink;
    sink.out = &out;
    return impl_->take(sink, max);
  }
  /// Blocks until a sample is waiting (true) or `timeout` passes (false).
  [[nodiscard]] bool wait_for_data(Duration timeout) { return impl_->wait_for_data(timeout); }
  /// Remote writers matched now.
  [[nodiscard]] std::int32_t matched_count() const noexcept { return state_->matched(); }
  [[nodiscard]] bool wait_for_matched(std::int32_t n, Duration timeout) const {
    return state_->wait_matched(n, timeout);
  }
  [[nodiscard]] const std::string& topic() const noexcept { return state_->topic(); }

 private:
  friend class Participant;
  Reader(std::shared_ptr<detail::ParticipantImpl> participant,
         std::shared_ptr<detail::EndpointState> state, std::unique_ptr<detail::ReaderImpl> impl)
      : participant_(std::move(participant)), state_(std::move(state)), impl_(std::move(impl)) {}
  std::shared_ptr<detail::ParticipantImpl> participant_;
  std::shared_ptr<detail::EndpointState> state_;
  std::unique_ptr<detail::ReaderImpl> impl_;
};

struct ParticipantOptions {
  /// Backend name ("fastdds", "cyclonedds"); empty: select_vendor(nullopt, nullopt).
  std::string vendor;
  std::uint32_t domain_id = 0;   ///< DDS domain; 0..232 keep ports valid
  std::string name = "fbsched";  ///< shown by discovery tools
  /// The run this participant belongs to (--run-id, FBSCHED_RUN_ID); empty: none.
  /// Every endpoint is then in the DDS partition partition_for(run_id), so two
  /// runs on one domain never match each other's endpoints.
  std::string run_id;
  /// Named QoS profiles; null means QosLibrary::builtin().
  std::shared_ptr<const QosLibrary> qos;
};

/// One DDS domain participant of the chosen vendor. Cheap to move; writers and
/// readers keep it alive. Creating one throws TransportError.
class Participant {
 public:
  explicit Participant(ParticipantOptions options);

  /// A writer with the QoS the library assigns to `topic`.
  template <Message T>
  Writer<T> create_writer(std::string_view topic, WriterOptions options = {}) {
    return create_writer<T>(topic, qos_->for_topic(topic), std::move(options));
  }
  template <Message T>
  Writer<T> create_writer(std::string_view topic, const QosProfile& qos,
                          WriterOptions options = {}) {
    auto state = std::make_shared<detail::EndpointState>(std::string(topic), true,
                                                         std::move(options.on_event), nullptr);
    auto impl = impl_->create_writer(spec<T>(topic, writer_qos(qos), state));
    return Writer<T>(impl_, std::move(state), std::move(impl));
  }
  /// A reader with the QoS the library assigns to `topic`.
  template <Message T>
  Reader<T> create_reader(std::string_view topic, ReaderOptions options = {}) {
    return create_reader<T>(topic, qos_->for_topic(topic), std::move(options));
  }
  template <Message T>
  Reader<T> create_reader(std::string_view topic, const QosProfile& qos,
                          ReaderOptions options = {}) {
    auto state = std::make_shared<detail::EndpointState>(std::string(topic), false,
                                                         std::move(options.on_event),
                                                         std::move(options.on_data_available));
    auto impl = impl_->create_reader(spec<T>(topic, qos, state));
    return Reader<T>(impl_, std::move(state), std::move(impl));
  }

  [[nodiscard]] const std::string& vendor() const noexcept { return vendor_; }
  [[nodiscard]] std::uint32_t domain_id() const noexcept { return domain_id_; }
  /// The run id (empty: none) and the DDS partition it puts every endpoint in.
  [[nodiscard]] const std::string& run_id() const noexcept { return run_id_; }
  [[nodiscard]] const QosLibrary& qos() const noexcept { return *qos_; }

 private:
  /// A writer's own history: keep-last `writer_depth` when the profile sets one.
  static QosProfile writer_qos(const QosProfile& qos) {
    if (qos.writer_depth <= 0) return qos;
    QosProfile w = qos;
    w.history = History::keep_last;
    w.depth = qos.writer_depth;
    return w;
  }
  template <Message T>
  static detail::EndpointSpec spec(std::string_view topic, const QosProfile& qos,
                                   std::shared_ptr<detail::EndpointState> state) {
    return {TopicType<T>::type_id, TopicType<T>::type_name, std::string(topic), qos,
            std::move(state),      &detail::type_ops<T>};
  }
  std::string vendor_;
  std::uint32_t domain_id_ = 0;
  std::string run_id_;
  std::shared_ptr<const QosLibrary> qos_;
  std::shared_ptr<detail::ParticipantImpl> impl_;
};

// ---- Choosing the backend ----------------------------------------------------

enum class VendorSource { command_line, environment, deployment, build_default };
[[nodiscard]] std::string_view to_string(VendorSource source) noexcept;

struct VendorChoice {
  std::string vendor;
  VendorSource source = VendorSource::build_default;
};

/// The one place that picks the DDS vendor, in this order:
///   1. `command_line` (--dds-vendor), 2. env FBSCHED_DDS_VENDOR,
///   3. `deployment` (the deployment YAML's value), 4. the build default.
/// Empty values count as absent. Logs the choice and where it came from.
/// Throws TransportError, listing the available vendors, if the chosen one
/// is unknown or not built into this binary.
VendorChoice select_vendor(std::optional<std::string_view> command_line,
                           std::optional<std::string_view> deployment);
/// Backends built into this binary, e.g. {"cyclonedds", "fastdds"}.
[[nodiscard]] std::vector<std::string> available_vendors();
/// The build default (CMake FBSCHED_DEFAULT_DDS_VENDOR).
[[nodiscard]] std::string_view default_vendor() noexcept;

// ---- Command line and environment ---------------------------------------------

/// Transport settings found on a command line.
struct TransportArgs {
  std::optional<std::string> vendor;       ///< --dds-vendor NAME
  std::optional<std::uint32_t> domain_id;  ///< --dds-domain N
  std::optional<std::string> qos_file;     ///< --qos-file PATH
  std::optional<std::string> run_id;       ///< --run-id ID
};

/// The DDS partition of run `run_id`: "fbsched.run." + run_id ("" for no run id).
[[nodiscard]] std::string partition_for(std::string_view run_id);
/// Throws TransportError unless `run_id` is 1..32 characters of [A-Za-z0-9_.-]
/// (it travels in TimeControl.run_id and names a partition, so no wildcards).
void check_run_id(std::string_view run_id, std::string_view origin);

/// Removes --dds-vendor, --dds-domain, --qos-file and --run-id (also as --opt=value)
/// from `args` and returns them. Throws TransportError on a missing or bad value.
TransportArgs extract_transport_args(std::vector<std::string>& args);

/// Resolves everything a participant needs: the vendor (select_vendor), the
/// domain (--dds-domain, then FBSCHED_DDS_DOMAIN, then `deployment_domain`,
/// then 0), the QoS library (--qos-file, then FBSCHED_QOS_FILE, then built-in)
/// and the run id (--run-id, then FBSCHED_RUN_ID, then none).
ParticipantOptions participant_options(const TransportArgs& args,
                                       std::optional<std::string_view> deployment_vendor,
                                       std::string name,
                                       std::optional<std::uint32_t> deployment_domain = {});

/// Redirects the transport's log lines (vendor choice, warnings). Not thread-safe:
/// call before creating participants.
void set_log_sink(std::function<void(std::string_view)> sink);

}  // namespace fbsched::transport
