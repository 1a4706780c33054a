<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS 0.10 on one host with multicast on the loopback interface: a sample for N readers goes
     out once to a multicast group on lo instead of N unicast sends (localhost.xml sends one copy per
     reader). Participant discovery goes to 239.255.0.1 on lo; ParticipantIndex none, so any number of
     processes fits. Nothing can leave the host: lo is the only interface used.
     When: one host or one network namespace, many processes (a world and a dozen agents or more).
     Kernel: Linux carries multicast on lo. Recommended set-up, as root in the namespace of the run:
         ip link set lo multicast on
         ip route add 239.0.0.0/8 dev lo      (or 224.0.0.0/4)
     Cyclone itself needs neither on Linux 6.x (checked in a fresh namespace): multicast="true" below
     makes it treat lo as multicast capable without the flag, and it pins the outgoing interface
     (IP_MULTICAST_IF), so the kernel needs no route for it; the route serves senders that do not pin
     it (they get ENETUNREACH without it). Without multicast="true" and without the flag Cyclone warns
     "lo is not multicast-capable: disabling multicast" and falls back to unicast.
     Use: every pursuit executable takes the option dds-profile FILE (two leading dashes; an XML comment
     cannot hold a double dash), or set CYCLONEDDS_URI=file://$PWD/config/cyclonedds/loopback-multicast.xml
     All processes of a run need this file (a peer without multicast on lo would not be discovered). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
      <EnableMulticastLoopback>true</EnableMulticastLoopback>
    </General>
    <Discovery>
      <ParticipantIndex>none</ParticipantIndex>
      <SPDPMulticastAddress>239.255.0.1</SPDPMulticastAddress>
    </Discovery>
  </Domain>
</CycloneDDS>
