#pragma once
// The pose-carrying messages of a bag that glassfuse reads but never writes: tf2_msgs/TFMessage
// (/tf, /tf_static; ROS 1's tf/tfMessage has the same layout) and nav_msgs/Odometry (its pose only;
// covariance and twist are skipped). Decoded from ROS 1 serialization or CDR like messages.hpp.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "glassfuse/ros/bag_reader.hpp"

namespace glassfuse::ros {

// One geometry_msgs/TransformStamped: `child` in `parent`, i.e. p_parent = rotation * p_child + translation.
struct FrameTransform {
  int64_t stamp_ns = 0;  // header stamp
  std::string parent, child;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

// tf2_msgs/TFMessage: its transforms (possibly none). Throws MessageError for bytes that do not decode.
std::vector<FrameTransform> decode_tf_message(const std::vector<uint8_t>& data, Serialization serialization);

// nav_msgs/Odometry: pose.pose of child_frame_id in header.frame_id. Throws MessageError.
FrameTransform decode_odometry(const std::vector<uint8_t>& data, Serialization serialization);

}  // namespace glassfuse::ros
