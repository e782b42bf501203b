# Scene channels: a frame's detections, the camera's transform, the pane map, the sonar's cone,
# diagnostics and the occupancy map as ROS 2 messages (CDR + ros2msg schema) for MCAP and Foxglove.
# No DDS: Fast CDR alone writes the bytes; the schema texts come from glassfuse_ros2_schemas.
add_library(glassfuse_scene STATIC scene_messages.cpp)
target_include_directories(glassfuse_scene PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_scene PUBLIC glassfuse_core glassfuse_map PRIVATE glassfuse_ros2_schemas fastcdr)
glassfuse_strict(glassfuse_scene)
