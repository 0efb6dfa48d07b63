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
    <!-- Repair of lost samples (docs/topics.md, "Repairing lost samples"): in lockstep
         the peer waits for the very sample that was lost, and only the writer's next
         heartbeat shows the gap. -->
    <Internal>
      <!-- Heartbeats every 1 ms (default 100 ms, at least 20 ms apart) while a sample is
           unacknowledged; none when everything is acknowledged. -->
      <HeartbeatInterval min="1ms" minsched="1ms" max="100ms">1ms</HeartbeatInterval>
      <!-- A heartbeat that shows a gap is NACKed at once (default 100 ms later). -->
      <NackDelay>0ms</NackDelay>
      <!-- A fixed high-water mark: the adaptive one (default) drops towards WhcLow when
           retransmits are asked for, and a lockstep writer then blocked until every sample
           was acknowledged, failing "reliable history full" after max_blocking at 10 %
           loss. 500 kB is far more than a lockstep run ever has in flight. -->
      <!-- Deleting a writer waits this long for readers to acknowledge what it holds
           (default 1 s): a frozen or stuck reader made every exit take 1 s, and a
           component must end within 1 s of SIGTERM (issue 11). fbsched waits for the
           acknowledgments it needs itself (the logger's `stopped`, the last status). -->
      <WriterLingerDuration>200ms</WriterLingerDuration>
      <Watermarks>
        <WhcAdaptive>false</WhcAdaptive>
        <WhcHigh>500kB</WhcHigh>
        <WhcHighInit>500kB</WhcHighInit>
      </Watermarks>
    </Internal>
    <Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>
  </Domain>
</CycloneDDS>
