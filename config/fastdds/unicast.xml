<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS 2.9 over unicast only, no multicast at all: for networks that drop multicast (clouds, VPNs,
     some WiFi, container overlays) and for several hosts that must not flood a shared LAN.
     Discovery: SPDP goes to each initial peer on the unicast discovery ports of participants
     k = 0 .. maxInitialPeersRange - 1 (7410 + 250 x domain + 2 x k). An explicit
     metatrafficUnicastLocatorList (any address, port from the participant) replaces the default
     locators, so no multicast group is joined or announced; data use the default unicast locators.
     128 processes fit behind one address: maxInitialPeersRange 128 (the built-in default is 4) and
     mutation_tries 127 (each process takes the first free port pair; the default, 100, leaves the 102nd
     process of a host silently without a unicast socket). Domain ids at most 231: 2.9 computes every
     peer port up front and exits the process when one exceeds 65535. Above k = 119 the ports overlap
     the next domain's: with that many processes run one domain per host.
     EDIT the initialPeersList: one locator per host of the run, this host included (or 127.0.0.1 for
     the processes on this host); the 192.0.2.x addresses are documentation placeholders (RFC 5737) that
     reach no one. Use numeric addresses: a host name is resolved by DNS when the file is parsed. Instead
     of editing, the pursuit executables' option peers HOST,HOST (two leading dashes) adds peers.
     What remains: every announcement goes to 128 ports of every peer (5 at start-up, then one every 3 s:
     cheap); processes of one host still exchange data over shared memory (transport pursuit_shm; drop
     it where /dev/shm is not shared, see udp-only.xml). No multicast socket, group or packet remains.
     Use: every pursuit executable takes the option dds-profile FILE (two leading dashes; an XML comment
     cannot hold a double dash), or set FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/config/fastdds/unicast.xml -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>pursuit_udp</transport_id>
      <type>UDPv4</type>
      <maxInitialPeersRange>128</maxInitialPeersRange>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>pursuit_shm</transport_id>
      <type>SHM</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="pursuit_unicast" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>pursuit_udp</transport_id>
        <transport_id>pursuit_shm</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator><udpv4/></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>192.0.2.1</address></udpv4></locator>
          <locator><udpv4><address>192.0.2.2</address></udpv4></locator>
        </initialPeersList>
        <mutation_tries>127</mutation_tries>
      </builtin>
    </rtps>
  </participant>
</profiles>
