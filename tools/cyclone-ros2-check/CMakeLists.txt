# cyclone-ros2-check: test-only. A ROS 2 camera driver + viewer on Cyclone DDS (rosidl's DDS IDL for
# the ROS 2 messages, written independently of idl/ros2 and compiled by Cyclone's idlc), run against
# `glassfuse node --ros2` by test_ros2_cyclone (docs/ros2-cyclone.md). Needs only Cyclone DDS and CLI11.
enable_language(C)
idlc_generate(TARGET cyclone_ros2_types
  FILES idl/builtin_interfaces/msg/Time_.idl idl/std_msgs/msg/Header_.idl idl/sensor_msgs/msg/RegionOfInterest_.idl
        idl/sensor_msgs/msg/Image_.idl idl/sensor_msgs/msg/CameraInfo_.idl idl/sensor_msgs/msg/Range_.idl
        idl/glassfuse_msgs/msg/GlassDetection_.idl idl/glassfuse_msgs/msg/GlassDetections_.idl
        idl/octomap_msgs/msg/Octomap_.idl
  INCLUDES "${CMAKE_CURRENT_SOURCE_DIR}/idl"
  BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/idl"
  FEATURES case-sensitive  # range_ in Range_, header_ beside Header_
  DEFAULT_EXTENSIBILITY final)  # ROS 2 Humble's types are final (plain CDR)
# The generated C in a library of its own: it gets none of the project's warning flags.
add_library(cyclone_ros2_types_c STATIC)
target_link_libraries(cyclone_ros2_types_c PRIVATE cyclone_ros2_types PUBLIC CycloneDDS::ddsc)
target_include_directories(cyclone_ros2_types_c PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
add_executable(cyclone-ros2-check main.cpp output_check.cpp)
target_link_libraries(cyclone-ros2-check PRIVATE cyclone_ros2_types_c CLI11::CLI11)
target_include_directories(cyclone-ros2-check PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
glassfuse_strict(cyclone-ros2-check)
target_compile_definitions(cyclone-ros2-check PRIVATE
  CYCLONE_CHECK_DEFAULT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-localhost.xml")
# The same for `glassfuse mapper --ros2`: a ROS 2 viewer reading the octree (octomap_msgs/Octomap).
add_executable(cyclone-octomap-check octomap_check.cpp)
target_link_libraries(cyclone-octomap-check PRIVATE cyclone_ros2_types_c CLI11::CLI11)
target_include_directories(cyclone-octomap-check PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
glassfuse_strict(cyclone-octomap-check)
target_compile_definitions(cyclone-octomap-check PRIVATE
  CYCLONE_CHECK_DEFAULT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-localhost.xml")
