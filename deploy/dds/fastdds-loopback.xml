<?xml version="1.0" encoding="UTF-8" ?>
<!--
  fbsched's default Fast DDS configuration: loopback only, no multicast, no
  shared memory (profile fbsched_loopback_shm, for FBSCHED_DDS_TRANSPORT=shm, adds it). fbsched loads this content itself (load_XML_profiles_string)
  and uses profile "fbsched_loopback", unless FASTDDS_DEFAULT_PROFILES_FILE or
  FASTRTPS_DEFAULT_PROFILES_FILE names a file, in which case that file's
  default participant profile is used instead. The profile below is marked
  is_default_profile="true", so this file named by either variable (or used by
  any Fast DDS program) keeps loopback only too.
  maxInitialPeersRange matches Cyclone's MaxAutoParticipantIndex: unicast
  discovery only reaches participant ids below it.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>fbsched_udp_lo</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>20</maxInitialPeersRange>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
      <!-- Fast DDS's shared-memory transport, for profile fbsched_loopback_shm only. -->
      <transport_descriptor>
        <transport_id>fbsched_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="fbsched_loopback" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <!-- A killed process's writers unmatch after this, not after 20 s. -->
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <!-- An explicit unicast metatraffic locator (port chosen by the
               well-known formula) stops Fast DDS joining 239.255.0.1. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports><transport_id>fbsched_udp_lo</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <!-- The same with shared memory for user data between processes of this
         host (FBSCHED_DDS_TRANSPORT=shm): discovery stays on loopback UDP.
         A killed process leaves its segments in /dev/shm: `fastdds shm clean`. -->
    <participant profile_name="fbsched_loopback_shm">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>fbsched_shm</transport_id>
          <transport_id>fbsched_udp_lo</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
