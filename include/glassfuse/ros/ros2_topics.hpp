#pragma once
// ROS topic names glassfuse uses on the ROS 2 wire and in MCAP files, as a ROS 2 system names them,
// and their DDS names (ROS 2's "rt/" prefix).
#include <stdexcept>
#include <string>

namespace glassfuse::ros {

struct Ros2Topics {
  std::string depth = "/tof/depth/image_raw";          // sensor_msgs/Image 16UC1 (mm) or 32FC1 (m)
  std::string camera_info = "/tof/depth/camera_info";  // sensor_msgs/CameraInfo
  // sensor_msgs/Image mono16 / 16UC1: the ToF's amplitude (IR intensity), paired with the depth by
  // stamp; "" = none (the node then never waits for one, docs/ros2.md)
  std::string amplitude = "/tof/amplitude/image_raw";
  std::string range = "/sonar/range";                  // sensor_msgs/Range
  std::string pose = "/tof/pose";                      // geometry_msgs/PoseStamped: the camera in the world
  std::string fused = "/glassfuse/fused_depth";        // sensor_msgs/Image, as the input's encoding
  std::string mask = "/glassfuse/glass_mask";          // sensor_msgs/Image mono8, 255 = glass
  std::string detections = "/glassfuse/detections";    // glassfuse_msgs/GlassDetections
  std::string frame_id = "tof";                        // header.frame_id of the camera's messages
  std::string sonar_frame_id = "sonar";
};

class TopicNameError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The DDS topic a ROS 2 node uses for a ROS topic name: "rt" + the fully qualified name. A relative
// name is put under `node_namespace` as ROS 2 does. TopicNameError for a name ROS 2 would refuse
// (empty, "//", a trailing "/", characters outside [A-Za-z0-9_/], a token starting with a digit).
std::string ros2_dds_topic(const std::string& ros_name, const std::string& node_namespace = "");

// Every topic checked as above, and no two resolving to the same DDS topic: an output named as an
// input would feed the node its own output (found by probing: 483 frames in from 3 sent).
void check_topics(const Ros2Topics& topics, const std::string& node_namespace = "");

}  // namespace glassfuse::ros
