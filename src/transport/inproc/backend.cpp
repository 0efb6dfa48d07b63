// SPDX-License-Identifier: Apache-2.0
// The in-process backend: the same typed Writer/Reader API over in-memory
// queues, with no DDS. Participants of one domain id in one process see each
// other; nothing leaves the process. Composition (`fbsched simulate
// --composed`) and the node tests run on it.
//
// Semantics, kept close to what the DDS backends give fbsched:
// - delivery is synchronous and lossless: write() copies the sample into every
//   matched reader's queue before it returns (best effort included);
// - keep_last depth d keeps the newest d samples per instance (key fields, see
//   instance_key) in a reader's queue; keep_all keeps everything;
// - transient_local writers replay their newest `depth` samples per instance
//   to readers that match later;
// - matched/unmatched events fire when endpoints of one topic appear or go;
//   data-available callbacks run on the writer's thread, once the sample is
//   takeable; the bus lock is recursive, so a callback may take or write.
//
// One lock per write and per take: every queue of a domain is guarded by its
// bus's (recursive) mutex, and nothing is allocated per sample once the
// readers' recycled sample objects exist (the messages carry their sequences
// inline, msg::Bounded). This is the hot path of a composed run.
#include <algorithm>
#include <array>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <fbsched/transport/backend.hpp>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>

namespace fbsched::transport::detail {
namespace {

struct Owned {
  void* p = nullptr;
  const TypeOps* ops = nullptr;
  std::uint64_t key = 0;
  std::int64_t stamp = 0;
  Owned() = default;
  Owned(void* ptr, const TypeOps* o, std::uint64_t k, std::int64_t t)
      : p(ptr), ops(o), key(k), stamp(t) {}
  Owned(const Owned& o)
      : p(o.p ? o.ops->clone(o.p) : nullptr), ops(o.ops), key(o.key), stamp(o.stamp) {}
  Owned(Owned&& o) noexcept : p(o.p), ops(o.ops), key(o.key), stamp(o.stamp) { o.p = nullptr; }
  Owned& operator=(Owned o) noexcept {
    std::swap(p, o.p);
    std::swap(ops, o.ops);
    key = o.key;
    stamp = o.stamp;
    return *this;
  }
  ~Owned() {
    if (p) ops->destroy(p);
  }
};

// The source timestamp: the real-time clock to within a tick (nothing in
// fbsched orders by it; a full clock read per sample costs more than the copy).
std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME_COARSE, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Trims `q` to the newest `depth` samples of instance `key`.
template <class Q>
void trim(Q& q, std::uint64_t key, std::int32_t depth) {
  std::int32_t n = 0;
  for (auto it = q.rbegin(); it != q.rend(); ++it)
    if (it->key == key) ++n;
  for (auto it = q.begin(); n > depth && it != q.end();) {
    if (it->key == key) {
      it = q.erase(it);
      --n;
    } else {
      ++it;
    }
  }
}

struct Bus;

// What both ends of a topic know about themselves.
struct End {
  std::string topic;
  int topic_id = -1;
  TypeId type{};
  QosProfile qos;
  std::shared_ptr<EndpointState> state;
  void set(const EndpointSpec& spec) {
    topic = spec.topic;
    type = spec.type;
    qos = spec.qos;
    state = spec.state;
  }
};

struct ReaderEnd : End {
  // Guarded by the bus mutex, like everything below but `size`.
  std::condition_variable_any ready;
  std::vector<Owned> queue;
  std::atomic<std::size_t> size{0};  // queue.size(), readable without the lock
  // Taken samples' objects, reused by the next writes: no allocation per
  // sample once a run is going.
  std::vector<void*> spare;
  const TypeOps* ops = nullptr;
  int waiters = 0;  // threads in wait_for_data
  bool keep_last = false;
  std::int32_t depth = 1;
  static constexpr std::size_t kMaxSpare = 64;

  ~ReaderEnd() {
    for (void* p : spare) ops->destroy(p);
  }
  void configure() {
    keep_last = qos.history == History::keep_last;
    depth = std::max(1, qos.depth);
  }
  void queued() {
    size.store(queue.size(), std::memory_order_release);
    if (waiters > 0) ready.notify_all();
  }
  void push(Owned s) {
    const std::uint64_t key = s.key;
    queue.push_back(std::move(s));
    if (keep_last) trim(queue, key, depth);
    queued();
  }
  /// Queues a copy of `sample` (or `sample` itself, moved, if `owned`), in a
  /// recycled object when there is one.
  void push_copy(const void* sample, std::uint64_t key, std::int64_t stamp, bool owned) {
    void* p = nullptr;
    if (spare.empty()) {
      p = ops->clone(sample);
    } else {
      p = spare.back();
      spare.pop_back();
      if (owned)
        ops->move_assign(const_cast<void*>(sample), p);
      else
        ops->copy_into(sample, p);
    }
    queue.emplace_back(p, ops, key, stamp);
    if (keep_last) trim(queue, key, depth);
    queued();
  }
};

struct WriterEnd : End {
  std::deque<Owned> history;  // transient_local only; guarded by the bus
};

// Every endpoint of one domain id in this process.
struct Bus {
  std::recursive_mutex mutex;
  std::vector<WriterEnd*> writers;
  std::vector<ReaderEnd*> readers;
  std::map<std::string, int, std::less<>> topics;  // topic name -> small id
  std::vector<std::vector<ReaderEnd*>> by_topic;   // readers per topic id: what a write walks
  int intern(const std::string& topic) {
    const int id = topics.emplace(topic, static_cast<int>(topics.size())).first->second;
    if (by_topic.size() <= static_cast<std::size_t>(id)) by_topic.resize(id + 1);
    return id;
  }
};

// One bus per domain and partition: endpoints of two runs never meet.
std::shared_ptr<Bus> bus_for(std::uint32_t domain, const std::string& partition) {
  static std::mutex m;
  static std::map<std::pair<std::uint32_t, std::string>, std::weak_ptr<Bus>> buses;
  const std::lock_guard lock(m);
  auto& w = buses[{domain, partition}];
  auto b = w.lock();
  if (!b) {
    b = std::make_shared<Bus>();
    w = b;
  }
  return b;
}

std::int32_t count_writers(const Bus& bus, const std::string& topic) {
  std::int32_t n = 0;
  for (const auto* w : bus.writers) n += w->topic == topic ? 1 : 0;
  return n;
}
std::int32_t count_readers(const Bus& bus, const std::string& topic) {
  std::int32_t n = 0;
  for (const auto* r : bus.readers) n += r->topic == topic ? 1 : 0;
  return n;
}

using Pending = std::vector<std::pair<std::shared_ptr<EndpointState>, StatusEvent>>;

StatusEvent match_event(bool up, std::int32_t now);

// A reader learns of a writer coming or going twice, as over DDS: its match
// count and its writers' liveliness.
void reader_events(Pending& events, const std::shared_ptr<EndpointState>& reader, bool up,
                   std::int32_t writers) {
  events.emplace_back(reader, match_event(up, writers));
  StatusEvent le;
  le.kind = EventKind::liveliness_changed;
  le.alive_count = writers;
  events.emplace_back(reader, le);
}

void fire(Pending& events) {
  for (auto& [state, e] : events) state->raise(e);
  events.clear();
}

StatusEvent match_event(bool up, std::int32_t now) {
  StatusEvent e;
  e.kind = up ? EventKind::matched : EventKind::unmatched;
  e.current_count = now;
  e.total_count = now;
  e.alive_count = now;
  return e;
}

class InprocWriter final : public WriterImpl {
 public:
  InprocWriter(std::shared_ptr<Bus> bus, const EndpointSpec& spec) : bus_(std::move(bus)) {
    if (spec.ops == nullptr) throw TransportError("inproc: endpoint without type operations");
    end_.set(spec);
    ops_ = spec.ops;
    Pending events;
    {
      const std::lock_guard lock(bus_->mutex);
      check_type();
      end_.topic_id = bus_->intern(end_.topic);
      bus_->writers.push_back(&end_);
      const auto writers = count_writers(*bus_, end_.topic);
      const auto readers = count_readers(*bus_, end_.topic);
      if (readers > 0) events.emplace_back(end_.state, match_event(true, readers));
      for (auto* r : bus_->readers)
        if (r->topic == end_.topic) reader_events(events, r->state, true, writers);
    }
    fire(events);
  }
  ~InprocWriter() override {
    Pending events;
    {
      const std::lock_guard lock(bus_->mutex);
      std::erase(bus_->writers, &end_);
      const auto writers = count_writers(*bus_, end_.topic);
      for (auto* r : bus_->readers)
        if (r->topic == end_.topic) reader_events(events, r->state, false, writers);
    }
    fire(events);
  }
  Status write(const void* sample) override { return deliver(sample, false); }
  Status write_owned(void* sample) override { return deliver(sample, true); }
  Status deliver(const void* sample, bool owned) {
    const std::int64_t stamp = now_ns();
    const std::lock_guard lock(bus_->mutex);
    // The key only matters where instances are told apart: keep_last
    // histories and the transient-local replay buffer.
    std::uint64_t key = 0;
    bool have_key = false;
    const auto key_of = [&] {
      if (!have_key) key = ops_->key(sample);
      have_key = true;
      return key;
    };
    if (end_.qos.durability == Durability::transient_local) {
      end_.history.emplace_back(ops_->clone(sample), ops_, key_of(), stamp);
      trim(end_.history, key, std::max(1, end_.qos.depth));
    }
    const auto& readers = bus_->by_topic[static_cast<std::size_t>(end_.topic_id)];
    const std::size_t n = readers.size();
    // An owned sample is moved into the last reader; the others get copies.
    for (std::size_t i = 0; i < n; ++i)
      readers[i]->push_copy(sample, readers[i]->keep_last ? key_of() : 0, stamp,
                            owned && i + 1 == n);
    // Under the (recursive) lock, so no reader can go meanwhile; by index,
    // as a callback may create endpoints.
    for (std::size_t i = 0; i < bus_->by_topic[static_cast<std::size_t>(end_.topic_id)].size(); ++i)
      bus_->by_topic[static_cast<std::size_t>(end_.topic_id)][i]->state->data_available();
    return {};
  }
  Status dispose(const void*) override { return {}; }
  Status wait_for_acknowledgments(Duration) override { return {}; }

 private:
  void check_type() const {
    for (const auto* w : bus_->writers)
      if (w->topic == end_.topic && w->type != end_.type)
        throw TransportError("inproc: topic " + end_.topic + " already has another type");
  }
  std::shared_ptr<Bus> bus_;
  WriterEnd end_;
  const TypeOps* ops_ = nullptr;
};

class InprocReader final : public ReaderImpl {
 public:
  InprocReader(std::shared_ptr<Bus> bus, const EndpointSpec& spec)
      : bus_(std::move(bus)), ops_(spec.ops) {
    end_.set(spec);
    end_.ops = spec.ops;
    end_.configure();
    Pending events;
    bool replayed = false;
    {
      const std::lock_guard lock(bus_->mutex);
      end_.topic_id = bus_->intern(end_.topic);
      bus_->readers.push_back(&end_);
      bus_->by_topic[static_cast<std::size_t>(end_.topic_id)].push_back(&end_);
      const auto writers = count_writers(*bus_, end_.topic);
      const auto readers = count_readers(*bus_, end_.topic);
      if (writers > 0) reader_events(events, end_.state, true, writers);
      for (auto* w : bus_->writers)
        if (w->topic == end_.topic) {
          events.emplace_back(w->state, match_event(true, readers));
          if (end_.qos.durability == Durability::transient_local)
            for (const auto& s : w->history) {
              end_.push(s);  // a copy
              replayed = true;
            }
        }
    }
    fire(events);
    if (replayed) end_.state->data_available();
  }
  ~InprocReader() override {
    Pending events;
    {
      const std::lock_guard lock(bus_->mutex);
      std::erase(bus_->readers, &end_);
      std::erase(bus_->by_topic[static_cast<std::size_t>(end_.topic_id)], &end_);
      const auto readers = count_readers(*bus_, end_.topic);
      for (auto* w : bus_->writers)
        if (w->topic == end_.topic) events.emplace_back(w->state, match_event(false, readers));
    }
    fire(events);
  }
  std::size_t take(SampleSink& sink, std::size_t max) override {
    // The hot path of a composed run: one lock, and no allocation once the
    // buffers have grown. The sink only moves into the caller's vector.
    if (end_.size.load(std::memory_order_acquire) == 0) return 0;
    const std::lock_guard lock(bus_->mutex);
    const std::size_t n = std::min(max, end_.queue.size());
    for (std::size_t i = 0; i < n; ++i) {
      Owned& s = end_.queue[i];
      SampleInfo info;
      info.source_timestamp_ns = s.stamp;
      ops_->move_into(s.p, sink.next(info));
      if (end_.spare.size() < ReaderEnd::kMaxSpare) {
        end_.spare.push_back(s.p);
        s.p = nullptr;
      }
    }
    if (n == end_.queue.size())
      end_.queue.clear();
    else
      end_.queue.erase(end_.queue.begin(), end_.queue.begin() + static_cast<std::ptrdiff_t>(n));
    end_.size.store(end_.queue.size(), std::memory_order_release);
    return n;
  }
  bool wait_for_data(Duration timeout) override {
    std::unique_lock lock(bus_->mutex);
    ++end_.waiters;
    const bool got = end_.ready.wait_for(lock, timeout, [&] { return !end_.queue.empty(); });
    --end_.waiters;
    return got;
  }

 private:
  std::shared_ptr<Bus> bus_;
  ReaderEnd end_;
  const TypeOps* ops_ = nullptr;
};

class InprocParticipant final : public ParticipantImpl {
 public:
  InprocParticipant(std::uint32_t domain, const std::string& partition)
      : bus_(bus_for(domain, partition)) {}
  std::unique_ptr<WriterImpl> create_writer(const EndpointSpec& spec) override {
    return std::make_unique<InprocWriter>(bus_, spec);
  }
  std::unique_ptr<ReaderImpl> create_reader(const EndpointSpec& spec) override {
    if (spec.ops == nullptr) throw TransportError("inproc: endpoint without type operations");
    return std::make_unique<InprocReader>(bus_, spec);
  }

 private:
  std::shared_ptr<Bus> bus_;
};

class InprocBackend final : public Backend {
 public:
  [[nodiscard]] std::string_view name() const override { return "inproc"; }
  std::unique_ptr<ParticipantImpl> create_participant(const ParticipantSpec& spec) override {
    return std::make_unique<InprocParticipant>(spec.domain_id, spec.partition);
  }
};

}  // namespace

void register_inproc_backend(BackendRegistry& registry) {
  registry.add(std::make_unique<InprocBackend>());
}

}  // namespace fbsched::transport::detail
