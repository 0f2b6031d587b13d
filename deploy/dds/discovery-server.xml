<?xml version="1.0" encoding="UTF-8"?>
<!--
  CoMuRoS discovery-server client profile, for large fleets: instead of every
  participant announcing itself to every other (traffic grows with the square of
  the number of processes), each one talks to a Fast DDS Discovery Server, which
  tells it only about the participants it shares topics with. Start the server
  (package fastdds-tools) on a machine every robot can reach:

    fast-discovery-server -i 0 -l 0.0.0.0 -p 11811

  and replace 127.0.0.1 below by that machine's address. The prefix is the one
  fast-discovery-server uses for server id 0 (-i 0). Tools on other DDS vendors
  (`comuros topic`, on Cyclone DDS) do not speak this protocol and see nothing.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>comuros_udp_ds</transport_id>
        <type>UDPv4</type>
        <!-- 4 MB (Linux caps it at net.core.rmem_max / wmem_max): with the
             system's 208 KB, discovery bursts of a large team overflow them.
             Give the server the same (`fast-discovery-server -x FILE ...` with a
             SERVER profile using such a transport; the scale benchmark
             writes one, docs/performance.md). -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="comuros_discovery_client" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <!-- How often a client pings a server it has not reached yet. -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>250000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>comuros_udp_ds</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
