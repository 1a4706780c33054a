<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS 0.10 over unicast only, no multicast at all: for networks that drop multicast (clouds,
     VPNs, some WiFi, container overlays) and for several hosts that must not flood a shared LAN.
     Discovery sends SPDP to every Peer below, on the unicast discovery port (7410 + 250 x domain +
     2 x index) of each participant index 0 .. MaxAutoParticipantIndex - 1; each process takes the first
     free index (ParticipantIndex auto). Cyclone 0.10.2 never grants the index MaxAutoParticipantIndex
     itself (checked: with indices 0..126 taken the next process fails with "Failed to find a free
     participant index"), so 127 processes fit behind one address; the default, 9, serves 9. A fixed
     ParticipantIndex may be 0..120; the auto maximum is bounded only by the port range: domain ids up
     to 231 (232 still runs but logs failed writes to port 65536). Beyond index 119 the ports overlap
     those of domain + 1: with that many processes run one domain per host.
     EDIT the Peers: one Peer per host of the run, this host included (or 127.0.0.1 for the processes
     on this host); the 192.0.2.x addresses are documentation placeholders (RFC 5737) that reach no one.
     HOST:PORT pins a port; a host name is resolved at start-up. Instead of editing, the pursuit
     executables' option peers HOST,HOST (two leading dashes) adds peers to this file's.
     Use: every pursuit executable takes the option dds-profile FILE (two leading dashes; an XML comment
     cannot hold a double dash), or set CYCLONEDDS_URI=file://$PWD/config/cyclonedds/unicast.xml
     Interface: with several, pin one, <NetworkInterface name="eth0"/> or address="192.168.1.10",
     inside <General><Interfaces>. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>127</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.0.2.1"/>
        <Peer address="192.0.2.2"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
