<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS 2.9 with UDP only: the built-in transports without shared memory, multicast discovery as
     on a LAN (the vendor's default).
     When: processes that share a network namespace but not /dev/shm: containers with network_mode host
     (docker/docker-compose.host.yml), several containers of one pod, network=container:X, sandboxes with
     a private /dev/shm. There the built-in shared-memory transport still announces shared-memory
     locators, the peers look local (same host id: hostname and addresses) and use them, and the samples
     land in segments the other side cannot see: discovery works, data silently never arrives. The
     world then refuses to start the run and names the pursuers that do not hear each other.
     Without multicast, add the hosts with the option peers HOST,HOST (two leading dashes; an XML
     comment cannot hold a double dash): the executables raise the participant range to 128 per address.
     Use: pursuit world|agent|launch|view with the option dds-profile config/fastdds/udp-only.xml, or
     FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/config/fastdds/udp-only.xml.
     Cyclone DDS needs no such file: the Debian 0.10.2 build contains shared memory (iceoryx) but it stays
     off unless a configuration sets SharedMemory/Enable true and an iceoryx RouDi daemon runs; none of
     config/cyclonedds enables it. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>pursuit_udp_only</transport_id>
      <type>UDPv4</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="pursuit_udp_only" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>pursuit_udp_only</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <!-- Fast DDS 2.9.1 tries 100 port pairs by default, so at most 101 processes fit on one host. -->
        <mutation_tries>127</mutation_tries>
      </builtin>
    </rtps>
  </participant>
</profiles>
