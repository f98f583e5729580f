<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 loopback-only configuration for ROS 2 / Cyclone users talking to pronk on
     one host: export CYCLONEDDS_URI=file://$PWD/config/dds/cyclonedds_localhost.xml -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
