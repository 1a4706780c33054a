<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS 0.10 with shared memory explicitly off: UDP only, multicast discovery as on a LAN.
     When: the Cyclone image of docker/docker-compose.host.yml, beside config/fastdds/udp-only.xml (the
     file that matters there: Fast DDS's shared memory is on by default). The Debian 0.10.2 build
     contains shared memory (iceoryx) but uses it only when a configuration enables it and an iceoryx RouDi
     daemon runs, so this file states the default rather than changing it.
     Use: pursuit world|agent|launch|view with the option dds-profile config/cyclonedds/udp-only.xml (two
     leading dashes; an XML comment cannot hold a double dash), or
     CYCLONEDDS_URI=file://$PWD/config/cyclonedds/udp-only.xml -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
  </Domain>
</CycloneDDS>
