<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS 0.10 on a LAN whose hosts and switches pass multicast: the vendor defaults, spelled out.
     Participant discovery (SPDP) goes to 239.255.0.1 on one network interface; endpoint discovery and data
     use unicast for a single reader and multicast where it saves sends. ParticipantIndex none (the 0.10
     default): unicast ports are picked by the kernel, so any number of processes fits on a host.
     When: several hosts on one L2 network with IGMP/multicast working (not a container, not WiFi that
     drops multicast). Without multicast use unicast.xml; on one host without multicast, localhost.xml.
     Use: every pursuit executable takes the option dds-profile FILE (two leading dashes; an XML comment
     cannot hold a double dash), or set CYCLONEDDS_URI=file://$PWD/config/cyclonedds/multicast.xml
     Interface: autodetermine picks the one Cyclone rates best. On a host with several (docker0, a VPN,
     wired and WiFi) pin it by name, <NetworkInterface name="eth0"/>, or by address,
     <NetworkInterface address="192.168.1.10"/> (IPv4: a zero host part matches the network).
     Every host of a run must use the same domain id and the same SPDPMulticastAddress.
     Check across two hosts: ddsperf pong on one, ddsperf ping on the other (cyclonedds-tools). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
      <MulticastTimeToLive>32</MulticastTimeToLive>
    </General>
    <Discovery>
      <ParticipantIndex>none</ParticipantIndex>
      <SPDPMulticastAddress>239.255.0.1</SPDPMulticastAddress>
    </Discovery>
  </Domain>
</CycloneDDS>
