#pragma once
// ROS topic names glassfuse uses in MCAP files, as a ROS 2 system would name them.
#include <string>

namespace glassfuse::ros {

struct Ros2Topics {
  std::string depth = "/tof/depth/image_raw";          // sensor_msgs/Image 16UC1 (mm) or 32FC1 (m)
  std::string camera_info = "/tof/depth/camera_info";  // sensor_msgs/CameraInfo
  std::string range = "/sonar/range";                  // sensor_msgs/Range
  std::string fused = "/glassfuse/fused_depth";        // sensor_msgs/Image, as the input's encoding
  std::string mask = "/glassfuse/glass_mask";          // sensor_msgs/Image mono8, 255 = glass
  std::string frame_id = "tof";                        // header.frame_id of the camera's messages
  std::string sonar_frame_id = "sonar";
};

}  // namespace glassfuse::ros
