// SPDX-License-Identifier: Apache-2.0
#pragma once
// The network configuration of one host of a multi-host deployment (`hosts:`,
// docs/multi-host.md), generated for both vendors from the deployment: unicast
// discovery to every host's address (no multicast), interfaces bound to the host's
// own address, and a participant cap computed from the deployment. Plain text: the
// launcher writes the files and points each process at them through the variables
// the transport reads (CYCLONEDDS_URI, FASTDDS_DEFAULT_PROFILES_FILE).

#include <filesystem>
#include <optional>
#include <string>

#include "fbsched/launch/deployment.hpp"

namespace fbsched::launch {

/// Participant lease in the generated configurations [s]. Longer than the partitions a run
/// rides out without rediscovery; a lost writer is still noticed by its topic's 1 s
/// liveliness lease (docs/topics.md).
inline constexpr int kHostLeaseSeconds = 10;

/// Highest participant index each host's participants take and every peer probes
/// (Cyclone MaxAutoParticipantIndex, Fast DDS maxInitialPeersRange): the most DDS
/// participants any one host runs (every component and fbsched-watch is one),
/// plus `observers` outside readers, plus 8 spare (third parties, restarts while an
/// old participant's ports are still taken), at least 10 and at most 100 (a domain
/// has 250 ports: 10 + 2 per index must stay inside it).
[[nodiscard]] int participant_cap(const Deployment& d, int observers);

/// Cyclone DDS configuration (a CYCLONEDDS_URI document) for host `self`.
[[nodiscard]] std::string cyclonedds_host_xml(const Deployment& d, const HostSpec& self, int cap);
/// Fast DDS XML profiles for host `self`; its participant profile is the default one.
[[nodiscard]] std::string fastdds_host_xml(const Deployment& d, const HostSpec& self, int cap);

struct HostNetwork {
  HostSpec host;
  int cap = 0;
  std::filesystem::path cyclonedds_file, fastdds_file;
  std::string cyclonedds_xml, fastdds_xml;
};

/// With --host (d.this_host set): this host's configuration, files under `<out>/dds/`,
/// and each of the host's processes pointed at them (CYCLONEDDS_URI=file://...,
/// FASTDDS_DEFAULT_PROFILES_FILE=...) unless its env: names its own. nullopt without --host.
[[nodiscard]] std::optional<HostNetwork> host_network(Deployment& d, int observers);

/// With --host: adds `watch@HOST`, an fbsched-watch process (from `bin_dir`) that shows
/// the whole run's status and ends when every `until: exit` component of every host has
/// stopped. It is `until: exit` on a host that has no `until: exit` process of its own
/// (a scheduler-only host then ends with the run), `until: stop` otherwise.
void add_watch_process(Deployment& d, const std::filesystem::path& bin_dir);

/// Writes the two files. Throws std::runtime_error naming the file on failure.
void write_host_network(const HostNetwork& n);

}  // namespace fbsched::launch
