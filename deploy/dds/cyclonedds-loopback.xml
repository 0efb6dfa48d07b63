<?xml version="1.0" encoding="UTF-8" ?>
<!--
  fbsched's default Cyclone DDS configuration: loopback only, no multicast.
  fbsched applies this content itself (dds_create_domain) unless CYCLONEDDS_URI
  is set, in which case Cyclone reads that instead (expert override).
  Unicast discovery probes participant indices 0..MaxAutoParticipantIndex on
  127.0.0.1, so at most that many participants per domain fit on this host.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
      <!-- A killed process's writers unmatch after this, not after 10 s. -->
      <LeaseDuration>2s</LeaseDuration>
    </Discovery>
    <Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>
  </Domain>
</CycloneDDS>
