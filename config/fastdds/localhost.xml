<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS, this machine only: UDP on 127.0.0.1 and shared memory, no multicast; unicast discovery of up
     to 64 participants per domain (the default of 4 loses processes beyond the fourth).
     Use: FASTRTPS_DEFAULT_PROFILES_FILE=config/fastdds/localhost.xml -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>pursuit_loopback</transport_id>
      <type>UDPv4</type>
      <maxInitialPeersRange>64</maxInitialPeersRange>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>pursuit_shm</transport_id>
      <type>SHM</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="pursuit_localhost" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>pursuit_loopback</transport_id>
        <transport_id>pursuit_shm</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <defaultUnicastLocatorList>
        <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
      </defaultUnicastLocatorList>
    </rtps>
  </participant>
</profiles>
