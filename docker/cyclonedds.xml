<?xml version="1.0" encoding="UTF-8"?>
<!-- bioforage's Cyclone DDS config inside a container on the compose network
     (docker/docker-compose.yml): configs/cyclonedds.xml with the container's own interface
     instead of lo, and unicast peers by service name: the world, the supervisor and the container
     itself (${HOSTNAME}, which compose sets to the service name; Cyclone expands it). Every
     process finds the world and the supervisor, and they find each agent when it announces
     itself, so an agent container that is stopped and started again rejoins; participants
     announce themselves every second (SPDPInterval, as --peers configs do), so a container cut
     off past the lease finds the others again within a second of coming back. Multicast stays
     off; message size, lease and participant range are the shipped config's. The image sets
     CYCLONEDDS_URI to this file (scripts/docker-image). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>110</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="world"/>
        <Peer Address="supervisor"/>
        <Peer Address="${HOSTNAME}"/>
      </Peers>
      <SPDPInterval>1s</SPDPInterval>
      <LeaseDuration>3s</LeaseDuration>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
