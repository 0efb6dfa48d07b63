// SPDX-License-Identifier: Apache-2.0
// Governance and permissions documents (OMG DDS Security 1.1, section 9.4).
#include <fbsched/transport/topics.hpp>
#include <sstream>

#include "fbsched/security/security.hpp"

namespace fbsched::security {
namespace {

namespace t = fbsched::transport::topics;
// Every launched run is in its own DDS partition (fbsched.run.<run id>, issue 10):
// without a partitions element a rule covers only the default partition.
constexpr const char* kPartitions =
    "          <partitions>\n            <partition>*</partition>\n          </partitions>\n";

// Every domain id a secure deployment may use: 0..230, the most that Cyclone
// DDS 0.10's access control parses (a deployment allows 0..232 otherwise).
constexpr const char* kDomains =
    "<domains><id_range><min>0</min><max>230</max></id_range></domains>";

}  // namespace

const std::vector<std::string>& known_roles() {
  static const std::vector<std::string> roles{"plant", "executor", "scheduler", "logger",
                                              "monitor"};
  return roles;
}

std::vector<std::string_view> writable_topics(std::string_view role) {
  // Who writes what: docs/topics.md. Status and heartbeat are every
  // component's own; a monitor writes nothing.
  if (role == "monitor") return {};
  std::vector<std::string_view> out{t::component_status, t::heartbeat};
  if (role == "scheduler") {
    out.push_back(t::period_command);
  } else if (role == "executor") {
    // The executor owns virtual time, so run control (time_control) is its alone.
    for (auto topic : {t::plant_sample_request, t::actuator_command, t::utilisation_report,
                       t::true_execution_times, t::job_statistics, t::invocation_record,
                       t::job_events, t::time_control})
      out.push_back(topic);
  } else if (role == "plant") {
    out.push_back(t::plant_output);
    out.push_back(t::plant_trace);
  }
  return out;
}

std::string governance_xml() {
  // Nothing is readable or writable without an authenticated, permitted
  // identity: unauthenticated participants are ignored, discovery and
  // liveliness are encrypted, and so are the data and submessages of every
  // topic; every RTPS message is signed. Not ENCRYPT for rtps_protection_kind:
  // Fast DDS 2.9 and Cyclone 0.10 do not match each other with it here
  // (docs/security.md, "Mixed vendors").
  std::ostringstream o;
  o << R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- fbsched DDS Security governance (written by `fbsched security init`; docs/security.md) -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      )"
    << kDomains << R"(
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
  return o.str();
}

std::string permissions_xml(const std::string& subject, std::string_view role,
                            const std::string& not_before, const std::string& not_after) {
  std::ostringstream o;
  o << R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- fbsched DDS Security permissions (written by `fbsched security init`; docs/security.md) -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="fbsched-)"
    << role << R"(">
      <subject_name>)"
    << subject << R"(</subject_name>
      <validity>
        <not_before>)"
    << not_before << R"(</not_before>
        <not_after>)"
    << not_after << R"(</not_after>
      </validity>
      <allow_rule>
        )"
    << kDomains << "\n";
  const auto topics = writable_topics(role);
  if (!topics.empty()) {
    o << "        <publish>\n          <topics>\n";
    for (auto topic : topics) o << "            <topic>" << topic << "</topic>\n";
    o << "          </topics>\n" << kPartitions << "        </publish>\n";
  }
  o << R"(        <subscribe>
          <topics>
            <topic>fbsched/*</topic>
          </topics>
)" << kPartitions
    << R"(        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  return o.str();
}

}  // namespace fbsched::security
