<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS 2.9 Discovery Server CLIENT: every process announces itself to one discovery server only,
     which tells it the participants and endpoints that matter to it; data then flow directly between
     the processes. No multicast, no fan-out of announcements to peer port ranges.
     When: many processes or hosts without multicast (clouds, VPNs), or when unicast.xml's fan-out to
     128 ports per peer is too much. Fast DDS only: Cyclone DDS 0.10 cannot be a client of it, so a
     mixed run cannot use this file (take unicast.xml on both vendors).
     Start the server first, on a host every process can reach (fastdds-tools):
         fastdds discovery -i 0 -l ADDRESS -p 11811
     Server id 0 has the GUID prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41 in Fast DDS 2.9 (the third
     octet is the id: id 1 is 44.53.01.5f...; fastdds discovery prints it at start). EDIT the
     placeholder 127.0.0.1:11811 below to ADDRESS:PORT of that server (127.0.0.1 serves one host).
     More servers: one RemoteServer each, with its own prefix; the client connects to all of them.
     An explicit metatrafficUnicastLocatorList keeps the client off the default multicast group; its own
     ports follow the participant (7410 + 250 x domain + 2 x k, mutation_tries 127 as in unicast.xml).
     Use: every pursuit executable takes the option dds-profile FILE (two leading dashes; an XML comment
     cannot hold a double dash), or set FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/config/fastdds/discovery-client.xml
     (Fast DDS 2.9 also turns a participant with default SIMPLE discovery into such a client when the
     environment has ROS_DISCOVERY_SERVER=127.0.0.1:11811.) -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="pursuit_discovery_client" is_default_profile="true">
    <rtps>
      <useBuiltinTransports>true</useBuiltinTransports>
      <builtin>
        <discovery_config>
          <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <locator><udpv4/></locator>
        </metatrafficUnicastLocatorList>
        <mutation_tries>127</mutation_tries>
      </builtin>
    </rtps>
  </participant>
</profiles>
