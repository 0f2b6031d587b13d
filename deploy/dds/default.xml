<?xml version="1.0" encoding="UTF-8"?>
<!--
  CoMuRoS default profile: Fast DDS's built-in transports (shared memory between
  processes of one machine, UDPv4 between machines) with the project's discovery
  timing. Use it on a single machine where throughput matters and no process is
  ever SIGKILLed (docs/dds.md: a killed peer can leave shared-memory ports unusable).

    FASTRTPS_DEFAULT_PROFILES_FILE=deploy/dds/default.xml comuros launch deploy/compose.yaml

  A profiles file owns the participant's transports and discovery: COMUROS_INTERFACE,
  COMUROS_PEERS and COMUROS_SHM are ignored while it is set (docs/deployment.md).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="comuros_default" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <!-- A dead peer is noticed within 2 s (Fast DDS's default is 20 s). -->
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <!-- Five quick announcements so peers on one machine match in tens of ms. -->
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
        <useBuiltinTransports>true</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
