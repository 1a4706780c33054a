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
  <!-- Reliable writers heartbeat every 200 ms instead of the backend's 50 ms (kept for lossy networks and
       late joiners across hosts): with 50 pursuers on a 2-core host, every writer's heartbeat to each of
       50 readers (and their acknowledgements) starved the agents, leases ran out and the agreement
       collapsed (29 rounds at 50 ms, 13 at 100 ms; 1 round in 4 of 5 epochs at 200 ms; docs/benchmarks.md). -->
  <data_writer profile_name="pursuit_localhost_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod>
        <sec>0</sec>
        <nanosec>200000000</nanosec>
      </heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
