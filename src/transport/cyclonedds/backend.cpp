// SPDX-License-Identifier: Apache-2.0
// Cyclone DDS 0.10 (C API) backend.
#include <dds/dds.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <fbsched/transport/backend.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "convert.hpp"
#include "embedded.hpp"
#include "security.hpp"
#include "validate.hpp"

namespace fbsched::transport::cyclonedds {
namespace {

dds_duration_t to_dds(Duration d) {
  return d == kInfinite ? DDS_INFINITY : d.count();
}

std::string rc_text(dds_return_t rc) {
  return std::string(dds_strretcode(rc));
}

QosPolicy to_policy(uint32_t id) {
  switch (id) {
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return QosPolicy::reliability;
    case DDS_DURABILITY_QOS_POLICY_ID:
      return QosPolicy::durability;
    case DDS_HISTORY_QOS_POLICY_ID:
      return QosPolicy::history;
    case DDS_DEADLINE_QOS_POLICY_ID:
      return QosPolicy::deadline;
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return QosPolicy::liveliness;
    case DDS_LIFESPAN_QOS_POLICY_ID:
      return QosPolicy::lifespan;
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return QosPolicy::ownership;
    case DDS_OWNERSHIPSTRENGTH_QOS_POLICY_ID:
      return QosPolicy::ownership_strength;
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return QosPolicy::destination_order;
    case DDS_PRESENTATION_QOS_POLICY_ID:
      return QosPolicy::presentation;
    case DDS_LATENCYBUDGET_QOS_POLICY_ID:
      return QosPolicy::latency_budget;
    case DDS_PARTITION_QOS_POLICY_ID:
      return QosPolicy::partition;
    case DDS_RESOURCELIMITS_QOS_POLICY_ID:
      return QosPolicy::resource_limits;
    case DDS_DURABILITYSERVICE_QOS_POLICY_ID:
      return QosPolicy::durability_service;
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return QosPolicy::data_representation;
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID:
      return QosPolicy::type_consistency;
    default:
      return QosPolicy::other;
  }
}

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

QosPtr make_qos(const QosProfile& p, bool writer) {
  QosPtr q(dds_create_qos());
  dds_qset_reliability(q.get(),
                       p.reliability == Reliability::reliable ? DDS_RELIABILITY_RELIABLE
                                                              : DDS_RELIABILITY_BEST_EFFORT,
                       to_dds(p.max_blocking));
  const bool tl = p.durability == Durability::transient_local;
  dds_qset_durability(q.get(), tl ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  const auto kind = p.history == History::keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST;
  dds_qset_history(q.get(), kind, p.depth);
  if (p.max_samples > 0)
    dds_qset_resource_limits(q.get(), DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, p.max_samples);
  if (tl) {
    // Cyclone replays transient-local data from durability_service (default
    // depth 1), not from history: keep the two in step, as Fast DDS does.
    dds_qset_durability_service(q.get(), 0, kind, p.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  dds_qset_deadline(q.get(), to_dds(p.deadline));
  dds_liveliness_kind_t lk = DDS_LIVELINESS_AUTOMATIC;
  if (p.liveliness == Liveliness::manual_by_participant) lk = DDS_LIVELINESS_MANUAL_BY_PARTICIPANT;
  if (p.liveliness == Liveliness::manual_by_topic) lk = DDS_LIVELINESS_MANUAL_BY_TOPIC;
  dds_qset_liveliness(q.get(), lk, to_dds(p.liveliness_lease));
  dds_qset_lifespan(q.get(), to_dds(p.lifespan));
  dds_qset_ownership(q.get(), p.ownership == Ownership::exclusive ? DDS_OWNERSHIP_EXCLUSIVE
                                                                  : DDS_OWNERSHIP_SHARED);
  if (writer) dds_qset_ownership_strength(q.get(), p.ownership_strength);
  return q;
}

// Domains this process created with fbsched's loopback configuration. Cyclone
// reads its configuration when a domain is first created, so fbsched creates
// the domain itself unless the user set CYCLONEDDS_URI.
class Domains {
 public:
  static Domains& instance() {
    static Domains* d = new Domains();  // never destroyed: see BackendRegistry
    return *d;
  }
  void acquire(std::uint32_t id) {
    std::lock_guard lock(mutex_);
    auto& entry = domains_[id];
    if (entry.second++ > 0) return;
    const char* uri = std::getenv("CYCLONEDDS_URI");
    bool shm = false;
    try {
      shm = detail::shared_memory_requested();
    } catch (...) {
      domains_.erase(id);
      throw;
    }
    if (uri != nullptr && *uri != '\0') {
      entry.first = 0;  // Cyclone applies CYCLONEDDS_URI when the participant is created
      detail::log("Cyclone DDS: domain " + std::to_string(id) + " configured by CYCLONEDDS_URI=" +
                  uri + (shm ? " (FBSCHED_DDS_TRANSPORT=shm ignored: the file decides)" : ""));
      return;
    }
    // Shared memory needs iox-roudi running (fbsched-launch starts it for `transport: shm`).
    const std::string config(shm ? detail::cyclonedds_shm_xml : detail::cyclonedds_loopback_xml);
    if (shm)
      detail::log("Cyclone DDS: domain " + std::to_string(id) +
                  " with shared memory (iceoryx) for keep-last fixed-size topics "
                  "(FBSCHED_DDS_TRANSPORT=shm)");
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(id), config.c_str());
    if (d < 0) {
      domains_.erase(id);
      throw TransportError("Cyclone DDS could not create domain " + std::to_string(id) +
                           " with fbsched's loopback configuration" +
                           (shm ? " and shared memory (is iox-roudi running?)" : "") + ": " +
                           rc_text(d));
    }
    entry.first = d;
  }
  void release(std::uint32_t id) {
    std::lock_guard lock(mutex_);
    auto it = domains_.find(id);
    if (it == domains_.end() || --it->second.second > 0) return;
    if (it->second.first > 0) dds_delete(it->second.first);
    domains_.erase(it);
  }

 private:
  std::mutex mutex_;
  std::map<std::uint32_t, std::pair<dds_entity_t, int>> domains_;
};

detail::EndpointState* state_of(void* arg) {
  return static_cast<detail::EndpointState*>(arg);
}

void raise(void* arg, EventKind kind, std::int32_t total, std::int32_t current = 0) {
  StatusEvent e;
  e.kind = kind;
  e.total_count = total;
  e.current_count = current;
  state_of(arg)->raise(std::move(e));
}

struct ListenerDeleter {
  void operator()(dds_listener_t* l) const { dds_delete_listener(l); }
};

std::unique_ptr<dds_listener_t, ListenerDeleter> writer_listener(detail::EndpointState* state) {
  std::unique_ptr<dds_listener_t, ListenerDeleter> l(dds_create_listener(state));
  dds_lset_publication_matched(
      l.get(), [](dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
        raise(arg, s.current_count_change >= 0 ? EventKind::matched : EventKind::unmatched,
              static_cast<std::int32_t>(s.total_count), static_cast<std::int32_t>(s.current_count));
      });
  dds_lset_offered_deadline_missed(
      l.get(), [](dds_entity_t, const dds_offered_deadline_missed_status_t s, void* arg) {
        raise(arg, EventKind::deadline_missed, static_cast<std::int32_t>(s.total_count));
      });
  dds_lset_offered_incompatible_qos(
      l.get(), [](dds_entity_t, const dds_offered_incompatible_qos_status_t s, void* arg) {
        StatusEvent e;
        e.kind = EventKind::incompatible_qos;
        e.total_count = static_cast<std::int32_t>(s.total_count);
        e.policy = to_policy(s.last_policy_id);
        state_of(arg)->raise(std::move(e));
      });
  dds_lset_liveliness_lost(
      l.get(), [](dds_entity_t, const dds_liveliness_lost_status_t s, void* arg) {
        raise(arg, EventKind::liveliness_lost, static_cast<std::int32_t>(s.total_count));
      });
  return l;
}

std::unique_ptr<dds_listener_t, ListenerDeleter> reader_listener(detail::EndpointState* state) {
  std::unique_ptr<dds_listener_t, ListenerDeleter> l(dds_create_listener(state));
  dds_lset_subscription_matched(
      l.get(), [](dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
        raise(arg, s.current_count_change >= 0 ? EventKind::matched : EventKind::unmatched,
              static_cast<std::int32_t>(s.total_count), static_cast<std::int32_t>(s.current_count));
      });
  dds_lset_requested_deadline_missed(
      l.get(), [](dds_entity_t, const dds_requested_deadline_missed_status_t s, void* arg) {
        raise(arg, EventKind::deadline_missed, static_cast<std::int32_t>(s.total_count));
      });
  dds_lset_requested_incompatible_qos(
      l.get(), [](dds_entity_t, const dds_requested_incompatible_qos_status_t s, void* arg) {
        StatusEvent e;
        e.kind = EventKind::incompatible_qos;
        e.total_count = static_cast<std::int32_t>(s.total_count);
        e.policy = to_policy(s.last_policy_id);
        state_of(arg)->raise(std::move(e));
      });
  dds_lset_liveliness_changed(l.get(),
                              [](dds_entity_t, const dds_liveliness_changed_status_t s, void* arg) {
                                StatusEvent e;
                                e.kind = EventKind::liveliness_changed;
                                e.alive_count = static_cast<std::int32_t>(s.alive_count);
                                e.not_alive_count = static_cast<std::int32_t>(s.not_alive_count);
                                state_of(arg)->raise(std::move(e));
                              });
  dds_lset_sample_lost(l.get(), [](dds_entity_t, const dds_sample_lost_status_t s, void* arg) {
    raise(arg, EventKind::sample_lost, static_cast<std::int32_t>(s.total_count));
  });
  dds_lset_sample_rejected(l.get(),
                           [](dds_entity_t, const dds_sample_rejected_status_t s, void* arg) {
                             StatusEvent e;
                             e.kind = EventKind::sample_rejected;
                             e.total_count = static_cast<std::int32_t>(s.total_count);
                             e.detail = "rejected by Cyclone DDS";
                             state_of(arg)->raise(std::move(e));
                           });
  dds_lset_data_available(l.get(),
                          [](dds_entity_t, void* arg) { state_of(arg)->data_available(); });
  return l;
}

dds_entity_t make_topic(dds_entity_t participant, const detail::EndpointSpec& spec) {
  const dds_entity_t t = dds_create_topic(participant, type_ops(spec.type).descriptor,
                                          spec.topic.c_str(), nullptr, nullptr);
  if (t < 0) {
    throw TransportError("Cyclone DDS could not create topic '" + spec.topic + "' of type " +
                         std::string(spec.type_name) + ": " + rc_text(t));
  }
  return t;
}

// A zero-initialised, suitably aligned C struct of the topic type.
class WireSample {
 public:
  explicit WireSample(std::size_t size)
      : storage_((size + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t)) {}
  void* get() { return storage_.data(); }
  void clear() { std::fill(storage_.begin(), storage_.end(), std::max_align_t{}); }

 private:
  std::vector<std::max_align_t> storage_;
};

class CycloneWriter final : public detail::WriterImpl {
 public:
  // `publisher`: 0 for the participant's implicit one.
  CycloneWriter(dds_entity_t participant, dds_entity_t publisher, const detail::EndpointSpec& spec)
      : type_(spec.type),
        ops_(type_ops(spec.type)),
        state_(spec.state),
        wire_(ops_.descriptor->m_size),
        topic_(make_topic(participant, spec)) {
    auto qos = make_qos(spec.qos, true);
    auto listener = writer_listener(state_.get());
    writer_ = dds_create_writer(publisher != 0 ? publisher : participant, topic_, qos.get(),
                                listener.get());
    if (writer_ < 0) {
      dds_delete(topic_);
      throw TransportError("Cyclone DDS could not create a writer on '" + spec.topic +
                           "' (QoS profile '" + spec.qos.name + "'): " + rc_text(writer_));
    }
  }
  ~CycloneWriter() override {
    dds_delete(writer_);  // waits for running listener callbacks
    dds_delete(topic_);
  }
  Status write(const void* sample) override { return send(sample, false); }
  Status dispose(const void* sample) override { return send(sample, true); }
  Status wait_for_acknowledgments(Duration timeout) override {
    const dds_return_t rc = dds_wait_for_acks(writer_, to_dds(timeout));
    if (rc == DDS_RETCODE_OK) return {};
    if (rc == DDS_RETCODE_TIMEOUT)
      return {Errc::timeout, "acknowledgments on " + state_->topic() + ": timed out"};
    return {Errc::middleware, "acknowledgments on " + state_->topic() + ": " + rc_text(rc)};
  }

 private:
  Status send(const void* sample, bool dispose) {
    if (auto s = detail::validate(type_, sample); !s.ok()) return s;
    std::lock_guard lock(mutex_);
    wire_.clear();
    ops_.to_wire(sample, wire_.get(), scratch_);
    const dds_return_t rc =
        dispose ? dds_dispose(writer_, wire_.get()) : dds_write(writer_, wire_.get());
    if (rc == DDS_RETCODE_OK) return {};
    const std::string what = std::string(dispose ? "dispose" : "write") + " on " + state_->topic();
    if (rc == DDS_RETCODE_TIMEOUT)
      return {Errc::timeout, what + ": timed out (reliable history full)"};
    if (rc == DDS_RETCODE_OUT_OF_RESOURCES)
      return {Errc::out_of_resources, what + ": out of resources"};
    return {Errc::middleware, what + ": " + rc_text(rc)};
  }

  TypeId type_;
  const TypeOps& ops_;
  std::shared_ptr<detail::EndpointState> state_;
  WireSample wire_;
  Scratch scratch_;
  dds_entity_t topic_ = 0;
  dds_entity_t writer_ = 0;
  std::mutex mutex_;
};

class CycloneReader final : public detail::ReaderImpl {
 public:
  // `subscriber`: 0 for the participant's implicit one.
  CycloneReader(dds_entity_t participant, dds_entity_t subscriber, const detail::EndpointSpec& spec)
      : type_(spec.type),
        ops_(type_ops(spec.type)),
        state_(spec.state),
        topic_(make_topic(participant, spec)) {
    auto qos = make_qos(spec.qos, false);
    auto listener = reader_listener(state_.get());
    reader_ = dds_create_reader(subscriber != 0 ? subscriber : participant, topic_, qos.get(),
                                listener.get());
    if (reader_ < 0) {
      dds_delete(topic_);
      throw TransportError("Cyclone DDS could not create a reader on '" + spec.topic +
                           "' (QoS profile '" + spec.qos.name + "'): " + rc_text(reader_));
    }
    // We only ever take, so "any sample present" means "unread data".
    condition_ = dds_create_readcondition(reader_, DDS_ANY_STATE);
    waitset_ = dds_create_waitset(participant);
    dds_waitset_attach(waitset_, condition_, 0);
  }
  ~CycloneReader() override {
    dds_delete(waitset_);
    dds_delete(reader_);  // also deletes the read condition
    dds_delete(topic_);
  }

  std::size_t take(detail::SampleSink& sink, std::size_t max) override {
    constexpr std::size_t kBatch = 32;
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    while (n < max) {
      void* samples[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const std::size_t want = std::min(kBatch, max - n);
      const dds_return_t got = dds_take(reader_, samples, infos, want, static_cast<uint32_t>(want));
      if (got <= 0) break;
      for (dds_return_t i = 0; i < got; ++i) {
        const auto& info = infos[i];
        SampleInfo si;
        si.valid_data = info.valid_data;
        si.instance_state = info.instance_state == DDS_IST_ALIVE ? InstanceState::alive
                            : info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED
                                ? InstanceState::disposed
                                : InstanceState::no_writers;
        si.source_timestamp_ns = info.source_timestamp;
        void* slot = sink.next(si);
        if (info.valid_data) {
          ops_.from_wire(samples[i], slot);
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
      dds_return_loan(reader_, samples, got);
      if (static_cast<std::size_t>(got) < want) break;
    }
    return n;
  }

  bool wait_for_data(Duration timeout) override {
    return dds_waitset_wait(waitset_, nullptr, 0, to_dds(timeout)) > 0;
  }

 private:
  TypeId type_;
  const TypeOps& ops_;
  std::shared_ptr<detail::EndpointState> state_;
  dds_entity_t topic_ = 0;
  dds_entity_t reader_ = 0;
  dds_entity_t condition_ = 0;
  dds_entity_t waitset_ = 0;
  std::uint64_t rejected_ = 0;
  std::mutex mutex_;
};

class CycloneParticipant final : public detail::ParticipantImpl {
 public:
  explicit CycloneParticipant(const detail::ParticipantSpec& spec) : domain_id_(spec.domain_id) {
    Domains::instance().acquire(domain_id_);
    QosPtr qos(dds_create_qos());
    dds_qset_entity_name(qos.get(), spec.name.c_str());
    const auto sec = detail::security_files();
    if (sec) {
      // DDS Security (docs/security.md): the builtin plugins, on this identity.
      for (const auto& [name, value] :
           detail::cyclonedds_security_properties(*sec, FBSCHED_CYCLONEDDS_SECURITY_DIR))
        dds_qset_prop(qos.get(), name.c_str(), value.c_str());
      detail::log("Cyclone DDS: DDS Security on, identity " + sec->dir);
    }
    participant_ =
        dds_create_participant(static_cast<dds_domainid_t>(domain_id_), qos.get(), nullptr);
    if (participant_ < 0) {
      Domains::instance().release(domain_id_);
      const char* uri = std::getenv("CYCLONEDDS_URI");
      throw TransportError(
          "Cyclone DDS could not create a participant on domain " + std::to_string(domain_id_) +
          ": " + rc_text(participant_) +
          (uri != nullptr && *uri != '\0'
               ? std::string(" (check the configuration in CYCLONEDDS_URI=") + uri + ")"
               : std::string()) +
          (sec ? " (DDS Security: the identity in " + std::string(detail::kSecurityEnv) +
                     " was refused; see Cyclone's log above)"
               : std::string()));
    }
    if (!spec.partition.empty()) use_partition(spec.partition);
  }
  ~CycloneParticipant() override {
    dds_delete(participant_);  // and its publisher and subscriber
    Domains::instance().release(domain_id_);
  }
  std::unique_ptr<detail::WriterImpl> create_writer(const detail::EndpointSpec& spec) override {
    return std::make_unique<CycloneWriter>(participant_, publisher_, spec);
  }
  std::unique_ptr<detail::ReaderImpl> create_reader(const detail::EndpointSpec& spec) override {
    return std::make_unique<CycloneReader>(participant_, subscriber_, spec);
  }

 private:
  // A run's partition (issue 10): one publisher and one subscriber in it hold
  // every endpoint of this participant.
  void use_partition(const std::string& partition) {
    QosPtr q(dds_create_qos());
    dds_qset_partition1(q.get(), partition.c_str());
    publisher_ = dds_create_publisher(participant_, q.get(), nullptr);
    subscriber_ = dds_create_subscriber(participant_, q.get(), nullptr);
    if (publisher_ < 0 || subscriber_ < 0) {
      const auto rc = publisher_ < 0 ? publisher_ : subscriber_;
      dds_delete(participant_);
      Domains::instance().release(domain_id_);
      throw TransportError("Cyclone DDS could not create a publisher/subscriber in partition '" +
                           partition + "': " + rc_text(rc));
    }
  }
  std::uint32_t domain_id_;
  dds_entity_t participant_ = 0;
  dds_entity_t publisher_ = 0, subscriber_ = 0;  // 0: the participant's implicit ones
};

class CycloneBackend final : public detail::Backend {
 public:
  std::string_view name() const override { return "cyclonedds"; }
  std::unique_ptr<detail::ParticipantImpl> create_participant(
      const detail::ParticipantSpec& spec) override {
    return std::make_unique<CycloneParticipant>(spec);
  }
};

}  // namespace
}  // namespace fbsched::transport::cyclonedds

namespace fbsched::transport::detail {
void register_cyclonedds_backend(BackendRegistry& registry) {
  registry.add(std::make_unique<cyclonedds::CycloneBackend>());
}
}  // namespace fbsched::transport::detail
