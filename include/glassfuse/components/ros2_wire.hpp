#pragma once
// The node's ROS 2 wire (docs/ros2.md): inputs from sensor_msgs/Image + CameraInfo, sensor_msgs/Range
// and geometry_msgs/PoseStamped on ROS 2 topics; the output as two sensor_msgs/Image (fused depth,
// glass mask) and glassfuse_msgs/GlassDetections. Converted at the boundary (glassfuse/ros/
// glassfuse_messages.hpp), so the component still sees its own messages.
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "DepthFrame.h"
#include "FusedDepth.h"
#include "PoseStamped.h"
#include "Range.h"
#include "glassfuse/ros/ros2_topics.hpp"

namespace glassfuse {

namespace dds {
class Participant;
}

struct Ros2InputCallbacks {
  std::function<void(msg::DepthFrame&)> frame;  // on the listener thread; may swap the frame out
  std::function<void(const msg::Range&)> range;
  std::function<void(const msg::PoseStamped&)> pose;
  // An image that cannot become a frame: "no_camera_info" (none seen yet), "camera_info_size" (its
  // size is not the image's), "camera_info_uncalibrated" (K has fx or fy 0).
  std::function<void(const std::string& reason)> frame_rejected;
  // Asked first, before anything is copied: true refuses the image (the callee counts it) and its
  // buffer is freed at once, so one oversized image does not stay in the reader's sample.
  std::function<bool(uint32_t width, uint32_t height, size_t bytes)> too_large = [](uint32_t, uint32_t, size_t) {
    return false;
  };
};

// Sensor-data QoS readers (best effort, volatile: what ROS 2 drivers publish matches). Frames are
// numbered in arrival order (ROS 2 headers carry no seq). Throws dds::DdsError or ros::TopicNameError.
class Ros2Inputs {
 public:
  Ros2Inputs(dds::Participant& participant, const ros::Ros2Topics& topics, const std::string& node_namespace,
             Ros2InputCallbacks callbacks);
  ~Ros2Inputs();  // no callback runs after this
  Ros2Inputs(const Ros2Inputs&) = delete;
  Ros2Inputs& operator=(const Ros2Inputs&) = delete;

  bool wait_for_depth_writers(int count, std::chrono::milliseconds timeout) const;
  unsigned long long depth_lost() const;      // as Fast DDS reports it
  unsigned long long depth_rejected() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reliable, volatile writers: readable by default-QoS subscribers (rviz2, ros2 topic echo) and by
// best-effort ones alike.
class Ros2Outputs {
 public:
  Ros2Outputs(dds::Participant& participant, const ros::Ros2Topics& topics, const std::string& node_namespace);
  ~Ros2Outputs();
  Ros2Outputs(const Ros2Outputs&) = delete;
  Ros2Outputs& operator=(const Ros2Outputs&) = delete;

  bool write(const msg::FusedDepth& fused);  // depth, mask, detections; false if any write failed
  int fused_readers() const;
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse
