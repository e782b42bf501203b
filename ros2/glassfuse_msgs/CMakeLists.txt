# A ROS 2 (colcon) package, not part of glassfuse's own build: copy or link ros2/glassfuse_msgs into
# a workspace's src/ and `colcon build --packages-select glassfuse_msgs` (docs/ros2.md).
cmake_minimum_required(VERSION 3.8)
project(glassfuse_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(sensor_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/GlassDetection.msg"
  "msg/GlassDetections.msg"
  DEPENDENCIES std_msgs sensor_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
