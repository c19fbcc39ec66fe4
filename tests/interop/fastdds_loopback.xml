<?xml version="1.0" encoding="UTF-8"?>
<!-- The Fast DDS side of the interop test (tests/interop/): loopback only, like
     configs/cyclonedds.xml on the Cyclone side. One UDPv4 transport whitelisted to 127.0.0.1 and
     no built-in transports (no shared memory, no other interface); every locator, the discovery
     (metatraffic) unicast one included, is 127.0.0.1; the multicast lists stay empty, so nothing
     is announced or sent on multicast; discovery goes to the unicast initial peer 127.0.0.1 (the
     ports of the first participant indices of the domain, the same well-known port mapping as
     Cyclone's). fastdds_peer checks every one of these at start-up. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>bioforage_loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxMessageSize>65500</maxMessageSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="bioforage_loopback" is_default_profile="true">
      <rtps>
        <name>bioforage interop peer</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>bioforage_loopback_udp</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
