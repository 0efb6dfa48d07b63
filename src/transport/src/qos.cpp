// SPDX-License-Identifier: Apache-2.0
#include <charconv>
#include <fbsched/config/yaml.hpp>
#include <fbsched/transport/error.hpp>
#include <fbsched/transport/qos.hpp>
#include <limits>
#include <stdexcept>

#include "embedded.hpp"

namespace fbsched::transport {

namespace {
constexpr double kMaxFiniteDuration = 365.0 * 86400.0 * 1e9;  // ns
}  // namespace

Duration parse_duration(std::string_view text) {
  if (text == "infinite") return kInfinite;
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || !(value >= 0.0)) {
    throw std::invalid_argument("bad duration " + config::quote(text) +
                                " (expected e.g. 100ms, 1.5s, 250us or infinite)");
  }
  const std::string_view unit(ptr, static_cast<std::size_t>(end - ptr));
  double scale = 0.0;
  if (unit == "ns")
    scale = 1.0;
  else if (unit == "us")
    scale = 1e3;
  else if (unit == "ms")
    scale = 1e6;
  else if (unit == "s")
    scale = 1e9;
  else
    throw std::invalid_argument("bad duration unit in " + config::quote(text) +
                                " (expected ns, us, ms or s)");
  // Finite and within a year ("inf" and "1e300s" parse as numbers; converting
  // them to integer nanoseconds would overflow).
  const double ns = value * scale;
  if (!(ns <= kMaxFiniteDuration))
    throw std::invalid_argument("bad duration " + config::quote(text) +
                                " (at most one year; use infinite for no limit)");
  return Duration(static_cast<Duration::rep>(ns));
}

namespace {

using config::Node;

Duration duration(const Node& n) {
  try {
    return parse_duration(n.text());
  } catch (const std::invalid_argument& e) {
    n.fail(e.what());
  }
}

std::int32_t integer(const Node& n, std::int32_t min) {
  return static_cast<std::int32_t>(n.integer(min, std::numeric_limits<std::int32_t>::max()));
}

constexpr std::string_view kUnknown = "unknown value";

// A {kind: K, <second>: V} mapping (history, liveliness, ownership).
template <class E, class F>
void kind_and(const Node& n, std::string_view second,
              std::initializer_list<std::pair<std::string_view, E>> kinds, E& kind,
              F&& read_second) {
  n.expect_map({"kind", second});
  if (const Node k = n["kind"]) kind = k.choice<E>(kinds, kUnknown);
  if (const Node v = n[second]) read_second(v);
}

QosProfile read_profile(const std::string& name, const Node& node) {
  node.expect_map({"reliability", "durability", "history", "deadline", "liveliness", "lifespan",
                   "ownership", "max_blocking", "writer_depth", "max_samples"});
  QosProfile q;
  q.name = name;
  if (const Node n = node["reliability"])
    q.reliability = n.choice<Reliability>(
        {{"reliable", Reliability::reliable}, {"best_effort", Reliability::best_effort}}, kUnknown);
  if (const Node n = node["durability"])
    q.durability = n.choice<Durability>(
        {{"volatile", Durability::volatile_}, {"transient_local", Durability::transient_local}},
        kUnknown);
  if (const Node n = node["history"])
    kind_and<History>(n, "depth",
                      {{"keep_last", History::keep_last}, {"keep_all", History::keep_all}},
                      q.history, [&](const Node& v) { q.depth = integer(v, 1); });
  if (const Node n = node["deadline"]) q.deadline = duration(n);
  if (const Node n = node["liveliness"])
    kind_and<Liveliness>(n, "lease",
                         {{"automatic", Liveliness::automatic},
                          {"manual_by_participant", Liveliness::manual_by_participant},
                          {"manual_by_topic", Liveliness::manual_by_topic}},
                         q.liveliness, [&](const Node& v) { q.liveliness_lease = duration(v); });
  if (const Node n = node["lifespan"]) q.lifespan = duration(n);
  if (const Node n = node["ownership"])
    kind_and<Ownership>(n, "strength",
                        {{"shared", Ownership::shared}, {"exclusive", Ownership::exclusive}},
                        q.ownership, [&](const Node& v) { q.ownership_strength = integer(v, 0); });
  if (const Node n = node["max_blocking"]) q.max_blocking = duration(n);
  if (const Node n = node["writer_depth"]) q.writer_depth = integer(n, 1);
  if (const Node n = node["max_samples"]) q.max_samples = integer(n, 1);
  return q;
}

// The transport's one error type, worded as before: "origin:line: key: message".
TransportError transport_error(const config::ConfigError& e) {
  std::string s = e.file();
  if (e.line() > 0) s += ":" + std::to_string(e.line());
  s += ": ";
  if (!e.key().empty()) s += e.key() + ": ";
  return TransportError(s + e.message());
}

}  // namespace

std::shared_ptr<const QosLibrary> QosLibrary::parse(std::string_view yaml,
                                                    const std::string& origin) {
  try {
    return from(config::parse_yaml(yaml, origin));
  } catch (const config::ConfigError& e) {
    throw transport_error(e);
  }
}

std::shared_ptr<const QosLibrary> QosLibrary::load_file(const std::string& path) {
  try {
    return from(config::load_yaml(path, "QoS file"));
  } catch (const config::ConfigError& e) {
    throw transport_error(e);
  }
}

std::shared_ptr<const QosLibrary> QosLibrary::from(const config::Node& root) {
  root.expect_map({"profiles", "topics"});
  auto lib = std::make_shared<QosLibrary>();
  const Node profiles = root["profiles"];
  if (!profiles.is_map()) profiles.fail("missing or not a mapping");
  for (const auto& [name, key, value] : profiles.entries())
    lib->profiles_.emplace(name, read_profile(name, value));
  if (const Node topics = root["topics"]) {
    if (!topics.is_map()) topics.fail("expected a mapping of topic: profile");
    for (const auto& [topic, key, value] : topics.entries()) {
      const std::string name = value.text();
      if (lib->profiles_.find(name) == lib->profiles_.end())
        value.fail("unknown QoS profile " + config::quote(name));
      lib->topics_.emplace(topic, name);
    }
  }
  return lib;
}

std::shared_ptr<const QosLibrary> QosLibrary::builtin() {
  static const std::shared_ptr<const QosLibrary> lib =
      parse(detail::builtin_qos_yaml, "built-in deploy/qos/fbsched-qos.yaml");
  return lib;
}

const QosProfile& QosLibrary::profile(std::string_view name) const {
  auto it = profiles_.find(name);
  if (it == profiles_.end()) {
    std::string names;
    for (const auto& n : profile_names()) names += (names.empty() ? "" : ", ") + n;
    throw TransportError("unknown QoS profile '" + std::string(name) + "' (available: " + names +
                         ")");
  }
  return it->second;
}

const QosProfile& QosLibrary::for_topic(std::string_view topic) const {
  auto it = topics_.find(topic);
  if (it == topics_.end()) {
    throw TransportError("topic '" + std::string(topic) +
                         "' has no QoS profile in the QoS library; pass a profile explicitly "
                         "or add it under 'topics:'");
  }
  return profile(it->second);
}

std::vector<std::string> QosLibrary::profile_names() const {
  std::vector<std::string> out;
  for (const auto& [name, p] : profiles_) out.push_back(name);
  return out;
}

}  // namespace fbsched::transport
