<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 profile for a vehicle and a ground station on a real network.
       CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/lan.xml  TUNNELFLY_DDS_IFACE=wlan0
     Uses the interface named in TUNNELFLY_DDS_IFACE (Cyclone expands ${VAR} in its config) and SPDP
     multicast discovery when the network carries multicast; on a network that drops multicast
     (many Wi-Fi access points) set AllowMulticast to false and list the peers' addresses below:
     then ParticipantIndex must stay "auto". Map snapshots are large reliable samples: a larger
     socket receive buffer avoids retransmission storms on a lossy link. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${TUNNELFLY_DDS_IFACE:-eth0}"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <!-- <Peer Address="192.168.1.10"/>  vehicle -->
        <!-- <Peer Address="192.168.1.20"/>  ground station -->
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
