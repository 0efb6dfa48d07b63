// SPDX-License-Identifier: Apache-2.0
// Fast DDS 2.9 backend.
#include <algorithm>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fbsched/transport/backend.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "convert.hpp"
#include "embedded.hpp"
#include "security.hpp"
#include "validate.hpp"

namespace fbsched::transport::fastdds {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using RC = eprosima::fastrtps::types::ReturnCode_t;

Duration_t to_fast(Duration d) {
  if (d == kInfinite) return eprosima::fastrtps::c_TimeInfinite;
  const auto ns = d.count();
  return Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                    static_cast<std::uint32_t>(ns % 1'000'000'000));
}

QosPolicy to_policy(dds::QosPolicyId_t id) {
  switch (id) {
    case dds::RELIABILITY_QOS_POLICY_ID:
      return QosPolicy::reliability;
    case dds::DURABILITY_QOS_POLICY_ID:
      return QosPolicy::durability;
    case dds::HISTORY_QOS_POLICY_ID:
      return QosPolicy::history;
    case dds::DEADLINE_QOS_POLICY_ID:
      return QosPolicy::deadline;
    case dds::LIVELINESS_QOS_POLICY_ID:
      return QosPolicy::liveliness;
    case dds::LIFESPAN_QOS_POLICY_ID:
      return QosPolicy::lifespan;
    case dds::OWNERSHIP_QOS_POLICY_ID:
      return QosPolicy::ownership;
    case dds::OWNERSHIPSTRENGTH_QOS_POLICY_ID:
      return QosPolicy::ownership_strength;
    case dds::DESTINATIONORDER_QOS_POLICY_ID:
      return QosPolicy::destination_order;
    case dds::PRESENTATION_QOS_POLICY_ID:
      return QosPolicy::presentation;
    case dds::LATENCYBUDGET_QOS_POLICY_ID:
      return QosPolicy::latency_budget;
    case dds::PARTITION_QOS_POLICY_ID:
      return QosPolicy::partition;
    case dds::RESOURCELIMITS_QOS_POLICY_ID:
      return QosPolicy::resource_limits;
    case dds::DURABILITYSERVICE_QOS_POLICY_ID:
      return QosPolicy::durability_service;
    case dds::DATAREPRESENTATION_QOS_POLICY_ID:
      return QosPolicy::data_representation;
    case dds::TYPECONSISTENCYENFORCEMENT_QOS_POLICY_ID:
      return QosPolicy::type_consistency;
    default:
      return QosPolicy::other;
  }
}

Status from_rc(const RC& rc, const std::string& what) {
  if (rc == RC::RETCODE_OK) return {};
  if (rc == RC::RETCODE_TIMEOUT)
    return {Errc::timeout, what + ": timed out (reliable history full)"};
  if (rc == RC::RETCODE_OUT_OF_RESOURCES)
    return {Errc::out_of_resources, what + ": out of resources"};
  return {Errc::middleware, what + ": Fast DDS error " + std::to_string(rc())};
}

// QoS common to writers and readers.
template <class Q>
void apply_common(const QosProfile& p, Q& q) {
  q.reliability().kind = p.reliability == Reliability::reliable ? dds::RELIABLE_RELIABILITY_QOS
                                                                : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.reliability().max_blocking_time = to_fast(p.max_blocking);
  q.durability().kind = p.durability == Durability::transient_local
                            ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind =
      p.history == History::keep_all ? dds::KEEP_ALL_HISTORY_QOS : dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = p.depth;
  // Fast DDS's defaults (10 instances, 400 samples each) would cap a fleet of
  // keyed executors and the keep-all streams. LENGTH_UNLIMITED leaves Fast DDS
  // 2.9 with a history that accepts nothing, so the limits are large instead.
  constexpr std::int32_t kMaxInstances = 4096;
  const std::int32_t per_instance = p.max_samples > 0                ? p.max_samples
                                    : p.history == History::keep_all ? 8192
                                                                     : std::max(p.depth, 1);
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = per_instance;
  q.resource_limits().max_samples = kMaxInstances * per_instance;
  q.deadline().period = to_fast(p.deadline);
  switch (p.liveliness) {
    case Liveliness::automatic:
      q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
      break;
    case Liveliness::manual_by_participant:
      q.liveliness().kind = dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS;
      break;
    case Liveliness::manual_by_topic:
      q.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
      break;
  }
  q.liveliness().lease_duration = to_fast(p.liveliness_lease);
  q.lifespan().duration = to_fast(p.lifespan);
  q.ownership().kind = p.ownership == Ownership::exclusive ? dds::EXCLUSIVE_OWNERSHIP_QOS
                                                           : dds::SHARED_OWNERSHIP_QOS;
  // Data sharing would put samples in /dev/shm; fbsched stays on loopback UDP.
  q.data_sharing().off();
}

// A reliable writer's heartbeat period while it has unacknowledged samples (docs/topics.md).
constexpr Duration kRepairHeartbeatPeriod = std::chrono::milliseconds(10);

class FastParticipant;

class FastWriter final : public detail::WriterImpl, private dds::DataWriterListener {
 public:
  FastWriter(FastParticipant& participant, const detail::EndpointSpec& spec);
  ~FastWriter() override;

  Status write(const void* sample) override {
    if (auto s = detail::validate(type_, sample); !s.ok()) return s;
    std::lock_guard lock(mutex_);
    ops_.to_wire(sample, wire_);
    return from_rc(writer_->write(wire_, dds::HANDLE_NIL), "write on " + state_->topic());
  }
  Status dispose(const void* sample) override {
    if (auto s = detail::validate(type_, sample); !s.ok()) return s;
    std::lock_guard lock(mutex_);
    ops_.to_wire(sample, wire_);
    return from_rc(writer_->dispose(wire_, dds::HANDLE_NIL), "dispose on " + state_->topic());
  }
  Status wait_for_acknowledgments(Duration timeout) override {
    const auto rc = writer_->wait_for_acknowledgments(to_fast(timeout));
    // Fast DDS 2.9 reports a wait that timed out as RETCODE_ERROR.
    if (rc == eprosima::fastrtps::types::ReturnCode_t::RETCODE_TIMEOUT ||
        rc == eprosima::fastrtps::types::ReturnCode_t::RETCODE_ERROR)
      return {Errc::timeout, "acknowledgments on " + state_->topic() + ": timed out"};
    return from_rc(rc, "acknowledgments on " + state_->topic());
  }

 private:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    StatusEvent e;
    e.kind = s.current_count_change >= 0 ? EventKind::matched : EventKind::unmatched;
    e.total_count = s.total_count;
    e.current_count = s.current_count;
    state_->raise(std::move(e));
  }
  void on_offered_deadline_missed(dds::DataWriter*,
                                  const dds::OfferedDeadlineMissedStatus& s) override {
    StatusEvent e;
    e.kind = EventKind::deadline_missed;
    e.total_count = s.total_count;
    state_->raise(std::move(e));
  }
  void on_offered_incompatible_qos(dds::DataWriter*,
                                   const dds::OfferedIncompatibleQosStatus& s) override {
    StatusEvent e;
    e.kind = EventKind::incompatible_qos;
    e.total_count = static_cast<std::int32_t>(s.total_count);
    e.policy = to_policy(s.last_policy_id);
    state_->raise(std::move(e));
  }
  void on_liveliness_lost(dds::DataWriter*, const dds::LivelinessLostStatus& s) override {
    StatusEvent e;
    e.kind = EventKind::liveliness_lost;
    e.total_count = static_cast<std::int32_t>(s.total_count);
    state_->raise(std::move(e));
  }

  FastParticipant& participant_;
  TypeId type_;
  const TypeOps& ops_;
  std::shared_ptr<detail::EndpointState> state_;
  dds::Topic* topic_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  void* wire_ = nullptr;
  std::mutex mutex_;
};

class FastReader final : public detail::ReaderImpl, private dds::DataReaderListener {
 public:
  FastReader(FastParticipant& participant, const detail::EndpointSpec& spec);
  ~FastReader() override;

  std::size_t take(detail::SampleSink& sink, std::size_t max) override {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    dds::SampleInfo info;
    while (n < max && reader_->take_next_sample(wire_, &info) == RC::RETCODE_OK) {
      SampleInfo si;
      si.valid_data = info.valid_data;
      si.instance_state = info.instance_state == dds::ALIVE_INSTANCE_STATE ? InstanceState::alive
                          : info.instance_state == dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE
                              ? InstanceState::disposed
                              : InstanceState::no_writers;
      si.source_timestamp_ns =
          static_cast<std::int64_t>(info.source_timestamp.seconds()) * 1'000'000'000 +
          info.source_timestamp.nanosec();
      void* slot = sink.next(si);
      if (info.valid_data) {
        ops_.from_wire(wire_, slot);
        if (auto s = detail::validate(type_, slot); !s.ok()) {
          sink.discard_last();
          StatusEvent e;
          e.kind = EventKind::sample_rejected;
          e.total_count = static_cast<std::int32_t>(++rejected_);
          e.detail = s.message();
          state_->raise(std::move(e));
          continue;
        }
      }
      ++n;
    }
    return n;
  }
  bool wait_for_data(Duration timeout) override {
    return reader_->wait_for_unread_message(to_fast(timeout));
  }

 private:
  void on_data_available(dds::DataReader*) override { state_->data_available(); }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    StatusEvent e;
    e.kind = s.current_count_change >= 0 ? EventKind::matched : EventKind::unmatched;
    e.total_count = s.total_count;
    e.current_count = s.current_count;
    state_->raise(std::move(e));
  }
  void on_requested_deadline_missed(dds::DataReader*,
                                    const dds::RequestedDeadlineMissedStatus& s) override {
    StatusEvent e;
    e.kind = EventKind::deadline_missed;
    e.total_count = s.total_count;
    state_->raise(std::move(e));
  }
  void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
    StatusEvent e;
    e.kind = EventKind::liveliness_changed;
    e.alive_count = s.alive_count;
    e.not_alive_count = s.not_alive_count;
    state_->raise(std::move(e));
  }
  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& s) override {
    StatusEvent e;
    e.kind = EventKind::incompatible_qos;
    e.total_count = static_cast<std::int32_t>(s.total_count);
    e.policy = to_policy(s.last_policy_id);
    state_->raise(std::move(e));
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override {
    StatusEvent e;
    e.kind = EventKind::sample_lost;
    e.total_count = s.total_count;
    state_->raise(std::move(e));
  }
  void on_sample_rejected(dds::DataReader*, const dds::SampleRejectedStatus& s) override {
    StatusEvent e;
    e.kind = EventKind::sample_rejected;
    e.total_count = static_cast<std::int32_t>(s.total_count);
    e.detail = "rejected by Fast DDS (resource limits)";
    state_->raise(std::move(e));
  }

  FastParticipant& participant_;
  TypeId type_;
  const TypeOps& ops_;
  std::shared_ptr<detail::EndpointState> state_;
  dds::Topic* topic_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  void* wire_ = nullptr;
  std::uint64_t rejected_ = 0;
  std::mutex mutex_;
};

// The participant QoS of the user's XML profiles file, if one is named:
// FASTDDS_DEFAULT_PROFILES_FILE (Fast DDS 3's name, which 2.9 itself ignores),
// else FASTRTPS_DEFAULT_PROFILES_FILE. The file's default participant profile
// (is_default_profile="true") applies; without one, Fast DDS's own defaults do
// (multicast on every interface), and fbsched says so. Loaded once per process.
std::optional<dds::DomainParticipantQos> user_participant_qos(
    dds::DomainParticipantFactory* factory) {
  static std::once_flag once;
  static std::optional<dds::DomainParticipantQos> qos;
  static std::string error;
  std::call_once(once, [&] {
    const char* var = "FASTDDS_DEFAULT_PROFILES_FILE";
    const char* file = std::getenv(var);
    if (file == nullptr || *file == '\0') {
      var = "FASTRTPS_DEFAULT_PROFILES_FILE";
      file = std::getenv(var);
    }
    if (file == nullptr || *file == '\0') return;
    const std::string named = std::string(var) + "=" + file;
    // load_profiles() alone does not report a malformed file, and would fall
    // back to multicast on every interface: parse the file explicitly first.
    if (factory->load_XML_profiles_file(file) != RC::RETCODE_OK) {
      error = "Fast DDS could not load the XML profiles in " + named +
              " (malformed or unreadable; see Fast DDS's log above)";
      return;
    }
    factory->load_profiles();
    qos = factory->get_default_participant_qos();
    if (*qos == dds::PARTICIPANT_QOS_DEFAULT) {
      detail::log("warning: " + named +
                  " has no participant profile marked is_default_profile=\"true\": Fast DDS's "
                  "defaults apply (multicast, every interface), not loopback only");
    } else {
      detail::log("Fast DDS: participant QoS from the default profile of " + named);
    }
  });
  if (!error.empty()) throw TransportError(error);
  return qos;
}

class FastParticipant final : public detail::ParticipantImpl {
 public:
  explicit FastParticipant(const detail::ParticipantSpec& spec) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos qos;
    const bool shm = detail::shared_memory_requested();
    if (const auto user = user_participant_qos(factory)) {
      qos = *user;
      static std::once_flag warned;
      if (shm)
        std::call_once(warned, [] {
          detail::log("Fast DDS: FBSCHED_DDS_TRANSPORT=shm ignored: the profiles file decides");
        });
    } else {
      static std::once_flag once;
      static RC loaded = RC::RETCODE_ERROR;
      std::call_once(once, [&] {
        loaded = factory->load_XML_profiles_string(detail::fastdds_loopback_xml.data(),
                                                   detail::fastdds_loopback_xml.size());
      });
      const std::string profile(shm ? detail::fastdds_shm_profile
                                    : detail::fastdds_loopback_profile);
      if (loaded != RC::RETCODE_OK ||
          factory->get_participant_qos_from_profile(profile, qos) != RC::RETCODE_OK) {
        throw TransportError("Fast DDS rejected fbsched's built-in profile " + profile);
      }
      static std::once_flag said;
      if (shm)
        std::call_once(said, [] {
          detail::log(
              "Fast DDS: shared-memory transport on, discovery on loopback UDP "
              "(FBSCHED_DDS_TRANSPORT=shm)");
        });
    }
    qos.name(spec.name);
    if (const auto sec = detail::security_files()) {
      // DDS Security (docs/security.md): the builtin plugins, on this identity.
      auto& props = qos.properties().properties();
      for (auto& [name, value] : detail::fastdds_security_properties(*sec))
        props.emplace_back(name, value);
      detail::log("Fast DDS: DDS Security on, identity " + sec->dir);
    }
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(spec.domain_id), qos);
    if (participant_ == nullptr) {
      throw TransportError("Fast DDS could not create a participant on domain " +
                           std::to_string(spec.domain_id) +
                           (detail::security_files() ? " (DDS Security: the identity in " +
                                                           std::string(detail::kSecurityEnv) +
                                                           " was refused; see Fast DDS's log above)"
                                                     : std::string()));
    }
    // A run's partition (issue 10): every endpoint of this participant is in it.
    dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
    dds::SubscriberQos sub_qos = dds::SUBSCRIBER_QOS_DEFAULT;
    if (!spec.partition.empty()) {
      pub_qos.partition().push_back(spec.partition.c_str());
      sub_qos.partition().push_back(spec.partition.c_str());
    }
    publisher_ = participant_->create_publisher(pub_qos);
    subscriber_ = participant_->create_subscriber(sub_qos);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      factory->delete_participant(participant_);
      throw TransportError("Fast DDS could not create a publisher/subscriber");
    }
  }

  ~FastParticipant() override {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  std::unique_ptr<detail::WriterImpl> create_writer(const detail::EndpointSpec& spec) override {
    return std::make_unique<FastWriter>(*this, spec);
  }
  std::unique_ptr<detail::ReaderImpl> create_reader(const detail::EndpointSpec& spec) override {
    return std::make_unique<FastReader>(*this, spec);
  }

  dds::Topic* acquire_topic(const detail::EndpointSpec& spec) {
    std::lock_guard lock(mutex_);
    const std::string type_name(spec.type_name);
    if (registered_.insert(type_name).second) {
      dds::TypeSupport ts(type_ops(spec.type).make_type());
      ts->setName(type_name.c_str());  // the real IDL name, not the renamed module
      ts->auto_fill_type_information(false);
      ts->auto_fill_type_object(false);
      if (ts.register_type(participant_) != RC::RETCODE_OK) {
        registered_.erase(type_name);
        throw TransportError("Fast DDS could not register type " + type_name);
      }
    }
    auto it = topics_.find(spec.topic);
    if (it != topics_.end()) {
      if (it->second.first->get_type_name() != type_name) {
        throw TransportError("topic '" + spec.topic + "' already exists with type " +
                             it->second.first->get_type_name() + ", not " + type_name);
      }
      ++it->second.second;
      return it->second.first;
    }
    dds::Topic* topic = participant_->create_topic(spec.topic, type_name, dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr)
      throw TransportError("Fast DDS could not create topic '" + spec.topic + "'");
    topics_.emplace(spec.topic, std::make_pair(topic, 1));
    return topic;
  }

  void release_topic(dds::Topic* topic) {
    std::lock_guard lock(mutex_);
    for (auto it = topics_.begin(); it != topics_.end(); ++it) {
      if (it->second.first == topic && --it->second.second == 0) {
        participant_->delete_topic(topic);
        topics_.erase(it);
        return;
      }
    }
  }

  dds::Publisher* publisher() { return publisher_; }
  dds::Subscriber* subscriber() { return subscriber_; }

 private:
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::set<std::string> registered_;
  std::map<std::string, std::pair<dds::Topic*, int>> topics_;
};

FastWriter::FastWriter(FastParticipant& participant, const detail::EndpointSpec& spec)
    : participant_(participant),
      type_(spec.type),
      ops_(type_ops(spec.type)),
      state_(spec.state),
      topic_(participant_.acquire_topic(spec)) {
  dds::DataWriterQos qos = participant_.publisher()->get_default_datawriter_qos();
  apply_common(spec.qos, qos);
  qos.ownership_strength().value = static_cast<std::uint32_t>(spec.qos.ownership_strength);
  if (spec.qos.liveliness_lease != kInfinite) {
    // Assert well inside the lease so that a live writer is never declared lost.
    qos.liveliness().announcement_period = to_fast(spec.qos.liveliness_lease / 3);
  }
  // Repair of a lost sample (docs/topics.md, "Repairing lost samples"). In lockstep the
  // peer waits for exactly the sample that was lost and nothing later shows the gap, so
  // only the writer's next heartbeat does: the default period (3 s) made a run at 10 %
  // loss take minutes. A heartbeat goes out only while a sample is unacknowledged, so a
  // short period costs nothing when idle; and a NACK is answered at once (default 5 ms).
  qos.reliable_writer_qos().times.heartbeatPeriod = to_fast(kRepairHeartbeatPeriod);
  qos.reliable_writer_qos().times.nackResponseDelay = to_fast(Duration(0));
  qos.reliable_writer_qos().times.nackSupressionDuration = to_fast(Duration(0));
  writer_ = participant_.publisher()->create_datawriter(topic_, qos, this, dds::StatusMask::all());
  if (writer_ == nullptr) {
    participant_.release_topic(topic_);
    throw TransportError("Fast DDS could not create a writer on '" + spec.topic +
                         "' (inconsistent QoS profile '" + spec.qos.name + "'?)");
  }
  wire_ = writer_->get_type()->createData();
}

FastWriter::~FastWriter() {
  writer_->set_listener(nullptr);
  writer_->get_type()->deleteData(wire_);
  participant_.publisher()->delete_datawriter(writer_);
  participant_.release_topic(topic_);
}

FastReader::FastReader(FastParticipant& participant, const detail::EndpointSpec& spec)
    : participant_(participant),
      type_(spec.type),
      ops_(type_ops(spec.type)),
      state_(spec.state),
      topic_(participant_.acquire_topic(spec)) {
  dds::DataReaderQos qos = participant_.subscriber()->get_default_datareader_qos();
  apply_common(spec.qos, qos);
  // A heartbeat that shows a gap is answered with a NACK at once (default 5 ms later).
  qos.reliable_reader_qos().times.heartbeatResponseDelay = to_fast(Duration(0));
  reader_ = participant_.subscriber()->create_datareader(topic_, qos, this, dds::StatusMask::all());
  if (reader_ == nullptr) {
    participant_.release_topic(topic_);
    throw TransportError("Fast DDS could not create a reader on '" + spec.topic +
                         "' (inconsistent QoS profile '" + spec.qos.name + "'?)");
  }
  wire_ = reader_->type()->createData();
}

FastReader::~FastReader() {
  reader_->set_listener(nullptr);
  reader_->type()->deleteData(wire_);
  participant_.subscriber()->delete_datareader(reader_);
  participant_.release_topic(topic_);
}

class FastBackend final : public detail::Backend {
 public:
  std::string_view name() const override { return "fastdds"; }
  std::unique_ptr<detail::ParticipantImpl> create_participant(
      const detail::ParticipantSpec& spec) override {
    return std::make_unique<FastParticipant>(spec);
  }
};

}  // namespace
}  // namespace fbsched::transport::fastdds

namespace fbsched::transport::detail {
void register_fastdds_backend(BackendRegistry& registry) {
  registry.add(std::make_unique<fastdds::FastBackend>());
}
}  // namespace fbsched::transport::detail
