<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS 2.9 on one host with multicast on the loopback interface: a sample for N readers goes out
     once to a multicast group on lo instead of N unicast sends (localhost.xml sends one copy per reader).
     UDPv4 only, bound to 127.0.0.1 (interfaceWhiteList; Fast DDS 2.9.1 takes addresses there, not
     interface names). Participant discovery to 239.255.0.1 (port 7400 + 250 x domain); every reader
     also listens on 239.255.0.2 (port 7401 + 250 x domain), and a writer with two or more readers on
     that group sends there once; avoid_builtin_multicast false lets endpoint discovery use the groups
     too. No shared-memory transport: the one multicast send on lo serves every local reader, and the
     profile also works where /dev/shm is not shared. Up to 128 processes (mutation_tries 127, see
     unicast.xml), domain ids at most 231.
     When: one host or one network namespace, many processes (a world and a dozen agents or more).
     Kernel: Linux carries multicast on lo. Recommended set-up, as root in the namespace of the run:
         ip link set lo multicast on
         ip route add 239.0.0.0/8 dev lo      (or 224.0.0.0/4)
     Fast DDS itself needed neither on Linux 6.x (checked in a fresh namespace): the whitelist pins the
     outgoing interface to 127.0.0.1 (IP_MULTICAST_IF) and the groups are joined on it; the route serves
     senders that do not pin it. Where the kernel refuses, use localhost.xml (unicast over 127.0.0.1).
     Use: every pursuit executable takes the option dds-profile FILE (two leading dashes; an XML comment
     cannot hold a double dash), or set FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/config/fastdds/loopback-multicast.xml
     All processes of a run need a loopback-multicast profile (this one, or the Cyclone one). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>pursuit_udp_lo</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="pursuit_loopback_multicast" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>pursuit_udp_lo</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <defaultUnicastLocatorList>
        <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
      </defaultUnicastLocatorList>
      <defaultMulticastLocatorList>
        <locator><udpv4><address>239.255.0.2</address></udpv4></locator>
      </defaultMulticastLocatorList>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <metatrafficMulticastLocatorList>
          <locator><udpv4><address>239.255.0.1</address></udpv4></locator>
        </metatrafficMulticastLocatorList>
        <avoid_builtin_multicast>false</avoid_builtin_multicast>
        <mutation_tries>127</mutation_tries>
      </builtin>
    </rtps>
  </participant>
</profiles>
