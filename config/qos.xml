<?xml version="1.0" encoding="UTF-8" ?>
<!-- glassfuse QoS for the 10 Hz 640x480 ToF stream. Why each value: docs/qos.md. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- One 16UC1 frame is 614,400 B; the default 512 KiB segment cannot hold it. 16 MiB holds many. -->
      <transport_descriptor>
        <transport_id>glassfuse_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
      </transport_descriptor>
      <!-- Large socket buffers stop fragment loss of best-effort frames (kernel cap here: 4 MiB). -->
      <transport_descriptor>
        <transport_id>glassfuse_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Onboard and same-host: shared memory first, UDP for other hosts (ground station). -->
    <participant profile_name="glassfuse_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>glassfuse_shm</transport_id>
          <transport_id>glassfuse_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- Fast first match: measured 3 s typical with the defaults, < 180 ms with these. -->
            <initialAnnouncements>
              <count>10</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- A ground station on another host: UDP only, with frame-sized buffers. -->
    <participant profile_name="glassfuse_participant_udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>glassfuse_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <initialAnnouncements>
              <count>10</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- ToF depth: newest frame matters, a lost one is replaced 100 ms later. The writer is RELIABLE
         only because Fast DDS 2.9 sends a BEST_EFFORT writer's samples over UDP even to a reader on
         the same host (docs/qos.md); towards the BEST_EFFORT depth_reader it repairs nothing. -->
    <data_writer profile_name="depth_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <!-- A writer must offer a deadline no longer than its readers request, or they never match. -->
        <deadline><period><sec>0</sec><nanosec>150000000</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="depth_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <!-- Payloads allocated per sample and freed when it is taken: with the default
           (PREALLOCATED_WITH_REALLOC) one 8192x8192 32FC1 frame grew a pooled payload to 256 MiB
           and the node kept it (85 MB -> 340 MB, never returned; test_node_memory). -->
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <!-- 10 Hz plus half a period of slack: a miss means the camera stalled. -->
        <deadline><period><sec>0</sec><nanosec>150000000</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- Sonar at 20 Hz: the sensor-data profile. -->
    <data_writer profile_name="range_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="range_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- Fused output: a RELIABLE writer matches best-effort and reliable readers (REP-2003).
         KEEP_LAST 2 keeps a slow reader from blocking the node. VOLATILE explicitly: the
         Fast DDS writer default is TRANSIENT_LOCAL. -->
    <data_writer profile_name="fused_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <!-- Navigation onboard: newest only. -->
    <data_reader profile_name="fused_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- Ground-station recorder: every frame the link can carry. -->
    <data_reader profile_name="fused_reader_reliable">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- Compressed fused output for the radio link (docs/qos.md "The compressed stream"):
         RELIABLE with fast repair. A 25 ms heartbeat lets a reader ask for a lost fragment within
         one frame period (Fast DDS's default is 3 s); KEEP_LAST 5 keeps half a second of frames
         available for repair, and bounds what a stuck link holds. -->
    <data_writer profile_name="fused_compressed_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>25000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>5000000</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="fused_compressed_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>5000000</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- Parameter service, events and diagnostics: small, must not be lost. -->
    <data_writer profile_name="service_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="service_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- Odometry poses (VIO / motion capture, camera rate or faster): sensor data, newest matters. -->
    <data_writer profile_name="pose_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="pose_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- The glass map: state, not a stream. RELIABLE + TRANSIENT_LOCAL with the newest sample kept,
         so a ground station that joins late gets the current map at once (the latched-topic idiom). -->
    <data_writer profile_name="map_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="map_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- The mapper's octree (glassfuse mapper): state, as the glass map. RELIABLE + TRANSIENT_LOCAL,
         newest kept: a viewer that joins late gets the last map at once. Asynchronous (set in code):
         a map of a few MB never holds the mapper's integration thread on the network. -->
    <data_writer profile_name="octomap_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="octomap_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- The ROS 2 wire (the ros2 option of node, replay, echo and record; docs/ros2.md), as ROS 2's own
         profiles: rclcpp's SensorDataQoS for the sensors (best effort, volatile, keep last 5); a
         best-effort reader matches a driver publishing either way. No deadline: a ROS 2 publisher
         offers none, and a reader asking for one would never match it. -->
    <data_writer profile_name="ros2_sensor_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="ros2_sensor_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <!-- As depth_reader: an oversized image's payload is freed, not pooled. -->
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- Outputs: RELIABLE + VOLATILE, so rviz2 and `ros2 topic echo` with their default QoS
         (reliable, volatile, keep last 10) match, and so do sensor-QoS subscribers. KEEP_LAST 2 as
         fused_writer: a slow reader never holds the node. -->
    <data_writer profile_name="ros2_output_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <!-- ROS 2's default QoS profile, as record and echo subscribe in ROS 2 mode. -->
    <data_reader profile_name="ros2_output_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
