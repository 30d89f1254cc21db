<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS transports of the cell: camera images (0.9 MB rgb, 1.2 MB depth) must fit a
     shared-memory segment (the default 0.5 MB one sends them as UDP fragments, which on a
     busy machine took seconds of reliable-repair round trips), UDP stays on loopback, and
     dead participants are dropped after 3 s. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>cell_shm</transport_id>
      <type>SHM</type>
      <segment_size>33554432</segment_size>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>cell_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="cell_participant" is_default_profile="true">
    <rtps>
      <!-- a killed node's endpoints leave discovery after 3 s (default 20 s), so that a
           restarted node is not shadowed by its dead predecessor -->
      <builtin>
        <discovery_config>
          <leaseDuration><sec>3</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
      <userTransports>
        <transport_id>cell_shm</transport_id>
        <transport_id>cell_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
