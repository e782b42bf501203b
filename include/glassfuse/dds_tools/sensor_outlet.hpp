#pragma once
// Where a replay's sensor messages go: glassfuse's own topics, or the ROS 2 wire (sensor_msgs/Image
// + CameraInfo, sensor_msgs/Range, geometry_msgs/PoseStamped under rt/ names; docs/ros2.md).
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "DepthFrame.h"
#include "PoseStamped.h"
#include "Range.h"
#include "glassfuse/ros/ros2_topics.hpp"

namespace glassfuse::dds {
class Participant;
}

namespace glassfuse::dds_tools {

class SensorOutlet {
 public:
  virtual ~SensorOutlet() = default;
  // True once a depth subscriber is matched (on the ROS 2 wire: to the image and its CameraInfo).
  virtual bool wait_for_readers(std::chrono::milliseconds timeout) const = 0;
  virtual bool write_frame(const msg::DepthFrame& frame) = 0;  // ROS 2: CameraInfo, then the image
  virtual bool write_range(const msg::Range& range) = 0;
  virtual bool write_pose(const msg::PoseStamped& pose) = 0;  // only if made with poses
};

struct SensorTopics {
  std::string depth, range, pose;         // glassfuse's topics (namespaced)
  std::optional<ros::Ros2Topics> ros2;    // set: the ROS 2 wire instead
  std::string node_namespace;             // for relative ROS 2 names
};

// Throws dds::DdsError or ros::TopicNameError.
std::unique_ptr<SensorOutlet> make_sensor_outlet(dds::Participant& participant, const SensorTopics& topics, bool poses);

}  // namespace glassfuse::dds_tools
