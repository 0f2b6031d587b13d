<?xml version="1.0" encoding="UTF-8"?>
<!--
  CoMuRoS unicast-peers profile, for networks without multicast (many Wi-Fi access
  points, VPNs, cloud networks): multicast discovery is off and every participant
  announces itself to the listed peers instead. Copy this file and list, in
  initialPeersList, the address of every machine of the system (this one included:
  processes on one machine find each other through it). Fast DDS tries the
  discovery ports of participant ids 0..maxInitialPeersRange-1 on each address,
  so maxInitialPeersRange must exceed the number of processes on the busiest machine.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>comuros_udp_unicast</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="comuros_unicast" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <!-- Giving a unicast metatraffic locator (any address, the port of this
               participant's id) and no multicast one turns multicast discovery off. -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4><address>0.0.0.0</address></udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4><address>127.0.0.1</address></udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>comuros_udp_unicast</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
