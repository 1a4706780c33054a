<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS 2.9 on a LAN whose hosts and switches pass multicast: the vendor defaults, spelled out.
     Built-in transports (UDPv4 on every interface, plus shared memory between processes of one host);
     SIMPLE discovery: participant announcements (SPDP) to 239.255.0.1, port 7400 + 250 x domain;
     endpoint discovery and data by unicast (avoid_builtin_multicast, the default).
     One change from the defaults: mutation_tries. Each process takes the first free unicast port pair
     7410 + 250 x domain + 2 x k, trying k = 0, 1, ... mutation_tries; with the default 100 the 102nd
     process on a host silently gets no unicast socket at all (checked with 2.9.1). 127 lets 128
     processes share a host; above k = 119 the ports overlap the next domain's, so run one domain per host
     then, and keep domain ids at most 231.
     When: several hosts on one L2 network with IGMP/multicast working. Without multicast use
     unicast.xml or discovery-client.xml; on one host without multicast, localhost.xml.
     Use: every pursuit executable takes the option dds-profile FILE (two leading dashes; an XML comment
     cannot hold a double dash), or set FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/config/fastdds/multicast.xml
     Interface: the built-in UDPv4 transport uses every interface. To pin one, give a UDPv4 transport
     descriptor with <interfaceWhiteList><address>192.168.1.10</address></interfaceWhiteList>, list it
     in userTransports and set useBuiltinTransports false (see loopback-multicast.xml); Fast DDS 2.9.1
     matches the whitelist against addresses only, an interface name (eth0) matches nothing. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="pursuit_multicast" is_default_profile="true">
    <rtps>
      <useBuiltinTransports>true</useBuiltinTransports>
      <builtin>
        <discovery_config>
          <discoveryProtocol>SIMPLE</discoveryProtocol>
        </discovery_config>
        <avoid_builtin_multicast>true</avoid_builtin_multicast>
        <mutation_tries>127</mutation_tries>
      </builtin>
    </rtps>
  </participant>
</profiles>
