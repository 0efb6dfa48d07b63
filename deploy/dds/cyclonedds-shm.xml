<?xml version="1.0" encoding="UTF-8" ?>
<!--
  fbsched's Cyclone DDS configuration with shared memory (iceoryx): the
  loopback configuration (cyclonedds-loopback.xml) plus <SharedMemory>.
  fbsched applies it when FBSCHED_DDS_TRANSPORT=shm (and CYCLONEDDS_URI is not
  set); `fbsched-launch` with `transport: shm` sets that and runs iox-roudi,
  which must be running before any participant is created.
  Cyclone 0.10 puts a topic on shared memory only for keep-last readers of
  fixed-size types (no sequences, no unbounded strings); everything else, and
  discovery, stays on loopback UDP (docs/transport.md).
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
      <LeaseDuration>2s</LeaseDuration>
    </Discovery>
    <SharedMemory>
      <Enable>true</Enable>
      <LogLevel>warn</LogLevel>
    </SharedMemory>
    <!-- Repair of lost samples: as in cyclonedds-loopback.xml, which gives the reasons. -->
    <Internal>
      <HeartbeatInterval min="1ms" minsched="1ms" max="100ms">1ms</HeartbeatInterval>
      <NackDelay>0ms</NackDelay>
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
