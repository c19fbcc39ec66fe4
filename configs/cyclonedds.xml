<?xml version="1.0" encoding="UTF-8"?>
<!-- bioforage's Cyclone DDS config: all traffic stays on loopback. Interface lo, multicast off,
     one unicast peer 127.0.0.1, participant index chosen automatically with room for 110
     participants per host. Compiled into every bioforage process and used unless CYCLONEDDS_URI
     is set; the domain id comes from each process's -\-domain. Tracing stays at warning; the
     warnings go into the process's log, and a warning repeated many times a second (one per
     failed send during a network outage) is summarised in one line per second with its count
     (transport/cyclone_log.h). A reliable writer heartbeats every 500 ms (Cyclone's default is
     100 ms): with unicast discovery every heartbeat of a discovery writer goes to every other
     participant, and at 64 agents those were 1.4 million datagrams before the first tick
     (docs/performance.md, "Start-up"); a lockstep sample carries its own heartbeat. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>110</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
      <LeaseDuration>3s</LeaseDuration>
    </Discovery>
    <Internal>
      <HeartbeatInterval>500ms</HeartbeatInterval>
    </Internal>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
