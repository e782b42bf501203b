<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 kept on this machine, able to talk to glassfuse's localhost-only Fast DDS
     participants (the localhost flag): UDP on 127.0.0.1 only, no multicast, unicast discovery. What a ROS 2 user with
     rmw_cyclonedds_cpp puts in CYCLONEDDS_URI for the same (docs/ros2-cyclone.md).
     - ParticipantIndex auto: unicast discovery needs well-known ports (7400 + 250 domain + 10 + 2 index),
       the ports Fast DDS's initial peer 127.0.0.1 probes; the 0.10 default ("none") picks random ones.
     - Peer 127.0.0.1: SPDP goes to the ports of participant indices 0..MaxAutoParticipantIndex there.
     - 4 MiB receive buffers, as Fast DDS's side: a 640x480 frame is ~460 UDP fragments. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
