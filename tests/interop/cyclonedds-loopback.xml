<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on the loopback interface alone: no multicast (lo has none), discovery by
     unicast to the well-known ports of this host's participants. What the interop test gives
     the Python client; densegrasp serve runs with ROS_LOCALHOST_ONLY=1 beside it. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
