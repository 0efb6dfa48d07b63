// SPDX-License-Identifier: Apache-2.0
#pragma once
// Configuration files compiled into the library, so that a binary applies
// fbsched's loopback defaults wherever it runs. Generated from deploy/ by CMake.

#include <string_view>

namespace fbsched::transport::detail {
extern const std::string_view builtin_qos_yaml;         // deploy/qos/fbsched-qos.yaml
extern const std::string_view fastdds_loopback_xml;     // deploy/dds/fastdds-loopback.xml
extern const std::string_view cyclonedds_loopback_xml;  // deploy/dds/cyclonedds-loopback.xml
extern const std::string_view cyclonedds_shm_xml;       // deploy/dds/cyclonedds-shm.xml
inline constexpr std::string_view fastdds_loopback_profile = "fbsched_loopback";
inline constexpr std::string_view fastdds_shm_profile = "fbsched_loopback_shm";

/// FBSCHED_DDS_TRANSPORT: "udp" (or unset, empty) keeps loopback UDP, "shm"
/// adds the vendor's shared-memory transport. Throws TransportError otherwise.
[[nodiscard]] bool shared_memory_requested();
}  // namespace fbsched::transport::detail
