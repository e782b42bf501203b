#include "ros2_options.hpp"

namespace glassfuse::cli {

void Ros2Options::add_to(CLI::App& command, bool inputs, bool outputs) {
  CLI::Option* ros2 = command.add_flag("--ros2", enabled,
                                       "ROS 2 wire: sensor_msgs/glassfuse_msgs types on ROS 2 topics (DDS name rt/ + "
                                       "the ROS name), ROS 2's QoS conventions; see docs/ros2.md");
  auto topic = [&](const char* flag, std::string& name, const char* what) {
    command.add_option(flag, name, std::string("ROS 2 topic of ") + what + " (with --ros2)")
        ->capture_default_str()
        ->needs(ros2);  // without --ros2 it would be ignored in silence
  };
  if (inputs) {
    topic("--ros2-depth", topics.depth, "the depth image (sensor_msgs/Image 16UC1 or 32FC1)");
    topic("--ros2-camera-info", topics.camera_info, "the depth camera's sensor_msgs/CameraInfo");
    topic("--ros2-amplitude", topics.amplitude,
          "the ToF's amplitude / IR image (sensor_msgs/Image mono16), paired with the depth by stamp; \"\" = none");
    topic("--ros2-range", topics.range, "the sonar's sensor_msgs/Range");
    topic("--ros2-pose", topics.pose, "the camera's geometry_msgs/PoseStamped in the world");
  }
  if (outputs) {
    topic("--ros2-fused", topics.fused, "the fused depth (sensor_msgs/Image)");
    topic("--ros2-mask", topics.mask, "the glass mask (sensor_msgs/Image mono8, 255 = glass)");
    topic("--ros2-detections", topics.detections, "the detections (glassfuse_msgs/GlassDetections)");
  }
}

std::optional<ros::Ros2Topics> Ros2Options::selected(const std::string& node_namespace) const {
  if (!enabled) return std::nullopt;
  ros::check_topics(topics, node_namespace);  // refuses a bad name before any DDS entity exists
  return topics;
}

}  // namespace glassfuse::cli
