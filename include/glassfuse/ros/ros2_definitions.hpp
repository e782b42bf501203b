#pragma once
// The ros2msg text of the ROS 2 types we read and write (what `ros2 interface show` prints, with the
// dependencies appended the way rosbag2's MCAP writer does), for MCAP schemas.
#include <string>
#include <vector>

namespace glassfuse::ros {

// The definition of "sensor_msgs/msg/Image" and the like, dependencies included; throws
// std::invalid_argument for a type we do not define.
std::string ros2msg_definition(const std::string& type);

std::vector<std::string> ros2msg_types();  // every type ros2msg_definition() knows

}  // namespace glassfuse::ros
