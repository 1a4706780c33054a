<?xml version="1.0" encoding="UTF-8" ?>
<!-- The fault tests' Fast DDS profile (tests/integration/harness.sh: faults.sh, launch_faults.sh):
     config/fastdds/localhost.xml without shared memory. A process killed with SIGKILL leaves its
     shared-memory port behind, and the process restarted in its place (same participant index, same port)
     was seen deaf for more than 10 s (docs/decisions.md). UDP through 127.0.0.1 only. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>pursuit_udp</transport_id>
      <type>UDPv4</type>
      <maxInitialPeersRange>64</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="pursuit_localhost_udp" is_default_profile="true">
    <rtps>
      <userTransports><transport_id>pursuit_udp</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <initialPeersList><locator><udpv4><address>127.0.0.1</address></udpv4></locator></initialPeersList>
      </builtin>
    </rtps>
  </participant>
</profiles>
