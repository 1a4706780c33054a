<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS on one host without multicast (a private network namespace, a container, lo only): unicast
     discovery through 127.0.0.1 of up to 64 participants per domain — the default reaches only 4 — plus
     shared memory between Fast DDS processes.
     Use: FASTRTPS_DEFAULT_PROFILES_FILE=config/fastdds/localhost.xml -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>pursuit_udp</transport_id>
      <type>UDPv4</type>
      <maxInitialPeersRange>64</maxInitialPeersRange>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>pursuit_shm</transport_id>
      <type>SHM</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="pursuit_localhost" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>pursuit_udp</transport_id>
        <transport_id>pursuit_shm</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>
</profiles>
