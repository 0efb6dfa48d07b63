#include <fbsched/transport/error.hpp>
#include <fbsched/transport/qos.hpp>

#include "embedded.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fbsched::transport {

Duration parse_duration(std::string_view text) {
  if (text == "infinite") return kInfinite;
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || value < 0.0) {
    throw std::invalid_argument("bad duration '" + std::string(text) +
                                "' (expected e.g. 100ms, 1.5s, 250us or infinite)");
  }
  const std::string_view unit(ptr, static_cast<std::size_t>(end - ptr));
  double scale = 0.0;
  if (unit == "ns") scale = 1.0;
  else if (unit == "us") scale = 1e3;
  else if (unit == "ms") scale = 1e6;
  else if (unit == "s") scale = 1e9;
  else throw std::invalid_argument("bad duration unit in '" + std::string(text) +
                                   "' (expected ns, us, ms or s)");
  return Duration(static_cast<Duration::rep>(value * scale));
}

namespace {

class Parser {
 public:
  explicit Parser(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
    std::ostringstream os;
    os << origin_;
    if (node.Mark().line >= 0) os << ':' << node.Mark().line + 1;
    os << ": " << key << ": " << what;
    throw TransportError(os.str());
  }

  std::string scalar(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a scalar");
    return node.Scalar();
  }

  template <class Enum>
  Enum choose(const YAML::Node& node, const std::string& key,
              std::initializer_list<std::pair<const char*, Enum>> options) const {
    const std::string value = scalar(node, key);
    std::string names;
    for (const auto& [name, e] : options) {
      if (value == name) return e;
      names += (names.empty() ? "" : ", ") + std::string(name);
    }
    fail(node, key, "unknown value '" + value + "' (expected one of: " + names + ")");
  }

  Duration duration(const YAML::Node& node, const std::string& key) const {
    try {
      return parse_duration(scalar(node, key));
    } catch (const std::invalid_argument& e) {
      fail(node, key, e.what());
    }
  }

  std::int32_t integer(const YAML::Node& node, const std::string& key, std::int32_t min) const {
    const std::string text = scalar(node, key);
    std::int32_t value = 0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || ptr != text.data() + text.size() || value < min) {
      fail(node, key, "expected an integer >= " + std::to_string(min) + ", got '" + text + "'");
    }
    return value;
  }

  void only_keys(const YAML::Node& map, const std::string& where,
                 std::initializer_list<const char*> allowed) const {
    if (!map.IsMap()) fail(map, where, "expected a mapping");
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      bool ok = false;
      std::string names;
      for (const char* a : allowed) {
        ok = ok || k == a;
        names += (names.empty() ? "" : ", ") + std::string(a);
      }
      if (!ok) fail(kv.first, where + "." + k, "unknown key (expected one of: " + names + ")");
    }
  }

  QosProfile profile(const std::string& name, const YAML::Node& node) const {
    const std::string at = "profiles." + name;
    only_keys(node, at, {"reliability", "durability", "history", "deadline", "liveliness",
                         "lifespan", "ownership", "max_blocking"});
    QosProfile q;
    q.name = name;
    if (auto n = node["reliability"]) {
      q.reliability = choose<Reliability>(n, at + ".reliability",
                                          {{"reliable", Reliability::reliable},
                                           {"best_effort", Reliability::best_effort}});
    }
    if (auto n = node["durability"]) {
      q.durability = choose<Durability>(n, at + ".durability",
                                        {{"volatile", Durability::volatile_},
                                         {"transient_local", Durability::transient_local}});
    }
    if (auto h = node["history"]) {
      only_keys(h, at + ".history", {"kind", "depth"});
      if (auto n = h["kind"]) {
        q.history = choose<History>(n, at + ".history.kind",
                                    {{"keep_last", History::keep_last}, {"keep_all", History::keep_all}});
      }
      if (auto n = h["depth"]) q.depth = integer(n, at + ".history.depth", 1);
    }
    if (auto n = node["deadline"]) q.deadline = duration(n, at + ".deadline");
    if (auto l = node["liveliness"]) {
      only_keys(l, at + ".liveliness", {"kind", "lease"});
      if (auto n = l["kind"]) {
        q.liveliness = choose<Liveliness>(
            n, at + ".liveliness.kind",
            {{"automatic", Liveliness::automatic},
             {"manual_by_participant", Liveliness::manual_by_participant},
             {"manual_by_topic", Liveliness::manual_by_topic}});
      }
      if (auto n = l["lease"]) q.liveliness_lease = duration(n, at + ".liveliness.lease");
    }
    if (auto n = node["lifespan"]) q.lifespan = duration(n, at + ".lifespan");
    if (auto o = node["ownership"]) {
      only_keys(o, at + ".ownership", {"kind", "strength"});
      if (auto n = o["kind"]) {
        q.ownership = choose<Ownership>(n, at + ".ownership.kind",
                                        {{"shared", Ownership::shared}, {"exclusive", Ownership::exclusive}});
      }
      if (auto n = o["strength"]) q.ownership_strength = integer(n, at + ".ownership.strength", 0);
    }
    if (auto n = node["max_blocking"]) q.max_blocking = duration(n, at + ".max_blocking");
    return q;
  }

 private:
  std::string origin_;
};

}  // namespace

std::shared_ptr<const QosLibrary> QosLibrary::parse(std::string_view yaml, const std::string& origin) {
  Parser p(origin);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw TransportError(origin + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  p.only_keys(root, "(top level)", {"profiles", "topics"});
  auto lib = std::make_shared<QosLibrary>();
  const YAML::Node profiles = root["profiles"];
  if (!profiles || !profiles.IsMap()) p.fail(root, "profiles", "missing or not a mapping");
  for (const auto& kv : profiles) {
    const std::string name = kv.first.Scalar();
    lib->profiles_.emplace(name, p.profile(name, kv.second));
  }
  if (const YAML::Node topics = root["topics"]) {
    if (!topics.IsMap()) p.fail(topics, "topics", "expected a mapping of topic: profile");
    for (const auto& kv : topics) {
      const std::string topic = kv.first.Scalar();
      const std::string profile = p.scalar(kv.second, "topics." + topic);
      if (lib->profiles_.find(profile) == lib->profiles_.end()) {
        p.fail(kv.second, "topics." + topic, "unknown QoS profile '" + profile + "'");
      }
      lib->topics_.emplace(topic, profile);
    }
  }
  return lib;
}

std::shared_ptr<const QosLibrary> QosLibrary::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TransportError("cannot read QoS file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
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
    throw TransportError("unknown QoS profile '" + std::string(name) + "' (available: " + names + ")");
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
