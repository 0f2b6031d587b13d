<?xml version="1.0" encoding="UTF-8"?>
<!--
  CoMuRoS explicit-interface profile: UDPv4 restricted to one local address, for
  machines with several networks (a robot with Wi-Fi and a wired sensor network,
  a laptop with VPN and Docker bridges) where discovery must use only one of them.
  Copy this file and replace 127.0.0.1 by the machine's address on the robot
  network (every process of that machine uses the same copy).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>comuros_udp_one_interface</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="comuros_interface" is_default_profile="true">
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
        </builtin>
        <userTransports>
          <transport_id>comuros_udp_one_interface</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
