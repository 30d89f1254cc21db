<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS transports of a fleet across machines (docs/fleet.md): UDP on every interface
     (the default fastdds.xml keeps UDP on loopback), large socket buffers for the camera
     images, no shared memory (tests/test_two_hosts.py: its hosts are network namespaces
     of one machine, which shared memory would cross without the link), and dead
     participants dropped after 3 s, as in fastdds.xml. Use:
     FASTRTPS_DEFAULT_PROFILES_FILE=$(ros2 pkg prefix grasp_bringup)/share/grasp_bringup/config/fastdds_hosts.xml -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>fleet_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="fleet_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>3</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
      <userTransports>
        <transport_id>fleet_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
