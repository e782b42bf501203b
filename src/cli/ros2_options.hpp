#pragma once
// --ros2 and the ROS topic names: shared by node, replay, echo and record (docs/ros2.md).
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "glassfuse/ros/ros2_topics.hpp"

namespace glassfuse::cli {

struct Ros2Options {
  bool enabled = false;
  ros::Ros2Topics topics;

  // `inputs`: the sensor topics' names (node, replay); `outputs`: the fused ones (node, echo, record).
  void add_to(CLI::App& command, bool inputs, bool outputs);
  // The topics when --ros2 was given, each checked as a ROS 2 name (ros::TopicNameError otherwise).
  std::optional<ros::Ros2Topics> selected(const std::string& node_namespace) const;
};

}  // namespace glassfuse::cli
