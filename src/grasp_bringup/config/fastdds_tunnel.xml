<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS transports of a fleet whose machines are joined by WireGuard (docs/fleet.md):
     as fastdds_hosts.xml (UDP, large socket buffers, no shared memory, dead participants
     dropped after 3 s), but on WireGuard interfaces only, so that no DDS packet leaves a
     machine outside the tunnel: wg0 (name yours here), and the two-host test's wg-local and
     wg-remote (grasp_bringup/host_link.py). Use:
     FASTRTPS_DEFAULT_PROFILES_FILE=$(ros2 pkg prefix grasp_bringup)/share/grasp_bringup/config/fastdds_tunnel.xml -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>fleet_tunnel_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <interfaceWhiteList>
        <interface>wg0</interface>
        <interface>wg-local</interface>
        <interface>wg-remote</interface>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="fleet_tunnel_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>3</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
      <userTransports>
        <transport_id>fleet_tunnel_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
