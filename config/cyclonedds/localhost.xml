<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS on one host without multicast (a private network namespace, a container, lo only): unicast
     discovery through 127.0.0.1 of up to 100 participants — the default serves only
     MaxAutoParticipantIndex + 1 = 10 processes per address. Reliable writers heartbeat every 200 ms
     instead of the backend's 50 ms (kept for lossy networks): with 50 processes on one host the heartbeats
     of discovery's own writers, unicast to every peer, are what the start-up spends its time on (52 agents
     found each other in 9.5 s, against 19.7 s at 50 ms and 20 s at Cyclone's 100 ms; docs/benchmarks.md).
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
    <Internal>
      <HeartbeatInterval>200ms</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
