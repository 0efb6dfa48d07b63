// SPDX-License-Identifier: Apache-2.0
#pragma once
// Vendor-neutral QoS profiles, and the named-profile library loaded from YAML
// (deploy/qos/fbsched-qos.yaml is the built-in default).

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace fbsched::config {
class Node;
}

namespace fbsched::transport {

using Duration = std::chrono::nanoseconds;
/// "Never": no deadline, no lease, no lifespan.
inline constexpr Duration kInfinite = Duration::max();

enum class Reliability { best_effort, reliable };
enum class Durability { volatile_, transient_local };
enum class History { keep_last, keep_all };
enum class Liveliness { automatic, manual_by_participant, manual_by_topic };
enum class Ownership { shared, exclusive };

/// The QoS of one endpoint. The same profile is used on both sides of a topic;
/// DDS's request/offer rules decide whether two different ones match.
struct QosProfile {
  std::string name = "default";  ///< for messages only
  Reliability reliability = Reliability::reliable;
  Durability durability = Durability::volatile_;
  History history = History::keep_last;
  /// keep_last depth per instance; with transient_local also the number of
  /// samples per instance a late joiner receives.
  std::int32_t depth = 1;
  Duration deadline = kInfinite;  ///< max gap between samples of an instance
  Liveliness liveliness = Liveliness::automatic;
  Duration liveliness_lease = kInfinite;  ///< writer counts as dead after this silence
  Duration lifespan = kInfinite;          ///< samples older than this are dropped
  Ownership ownership = Ownership::shared;
  std::int32_t ownership_strength = 0;  ///< writers only, exclusive ownership
  /// How long a reliable write may block on a full history before it fails.
  Duration max_blocking = std::chrono::milliseconds(1000);
  /// Writers only: keep the last `writer_depth` samples per instance, whatever
  /// `history` says (0: as `history`). A reliable writer then never waits for a
  /// reader that falls further behind: that reader loses its oldest samples
  /// (docs/topics.md, "Slow and stuck readers"). Readers keep `history`.
  std::int32_t writer_depth = 0;
  /// Readers only: at most this many samples held per instance (0: the
  /// backend's own limit: Fast DDS 8192 for keep-all, Cyclone none). A reader
  /// whose cache is full acknowledges nothing more until it takes.
  std::int32_t max_samples = 0;

  bool operator==(const QosProfile&) const = default;
};

/// Named profiles plus the default profile of each topic.
/// Immutable after loading; safe to share between threads.
class QosLibrary {
 public:
  /// The library compiled in from deploy/qos/fbsched-qos.yaml.
  static std::shared_ptr<const QosLibrary> builtin();
  /// Parse YAML text through the checked reader (fbsched/config/yaml.hpp:
  /// duplicate and unknown keys are errors); `origin` names the source in
  /// error messages. Throws TransportError "origin:line: key: message".
  static std::shared_ptr<const QosLibrary> parse(std::string_view yaml, const std::string& origin);
  /// Load a file (see parse()).
  static std::shared_ptr<const QosLibrary> load_file(const std::string& path);

  /// Throws TransportError listing the available names if `name` is unknown.
  [[nodiscard]] const QosProfile& profile(std::string_view name) const;
  /// The profile configured for `topic`; throws if the topic has none.
  [[nodiscard]] const QosProfile& for_topic(std::string_view topic) const;
  [[nodiscard]] std::vector<std::string> profile_names() const;

 private:
  static std::shared_ptr<const QosLibrary> from(const config::Node& root);

  std::map<std::string, QosProfile, std::less<>> profiles_;
  std::map<std::string, std::string, std::less<>> topics_;
};

/// "infinite", or a number with a unit: ns, us, ms, s. Throws std::invalid_argument.
Duration parse_duration(std::string_view text);

}  // namespace fbsched::transport
