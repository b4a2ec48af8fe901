<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 profile for vehicle and ground on one machine (tests, demo):
       CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml
     lo has no MULTICAST flag here, so discovery is unicast to 127.0.0.1. AllowMulticast=false
     needs ParticipantIndex=auto (without it discovery fails silently); the default
     MaxAutoParticipantIndex (9) allows only 10 participants per host, too few for parallel tests. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
