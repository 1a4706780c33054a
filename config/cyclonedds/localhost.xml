<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS on one host without multicast (a private network namespace, a container, lo only): unicast
     discovery through 127.0.0.1 of up to 100 participants — the default serves only
     MaxAutoParticipantIndex + 1 = 10 processes per address.
     Use: CYCLONEDDS_URI=file://$PWD/config/cyclonedds/localhost.xml -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
