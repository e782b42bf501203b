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
  // An amplitude image refused before pairing: "amplitude_size_mismatch" (not the CameraInfo's
  // size, more bytes than a 16-bit image of it could hold, or no CameraInfo yet); its buffer is freed.
  std::function<void(const std::string& reason)> amplitude_rejected = [](const std::string&) {};
};

// How long a depth image waits for the amplitude image of its stamp while an amplitude writer is
// matched: drivers publish the two back to back from one capture (royale's listener,
// pico_flexx_driver's publish loop), so on one host the pair arrives within about a millisecond;
// 20 ms stays below one frame period up to 45 fps, so a lost amplitude costs a frame at most that.
inline constexpr std::chrono::milliseconds kAmplitudeWait{20};

// Sensor-data QoS readers (best effort, volatile: what ROS 2 drivers publish matches). Frames are
// numbered in arrival order (ROS 2 headers carry no seq). With an amplitude topic, each depth image
// is paired with the amplitude image of its header stamp (AmplitudePairing, waiting at most
// `amplitude_wait`); without one, or while no amplitude writer is matched, frames go on at once.
// Throws dds::DdsError or ros::TopicNameError.
class Ros2Inputs {
 public:
  Ros2Inputs(dds::Participant& participant, const ros::Ros2Topics& topics, const std::string& node_namespace,
             Ros2InputCallbacks callbacks, std::chrono::nanoseconds amplitude_wait = kAmplitudeWait);
  ~Ros2Inputs();  // no callback runs after this
  Ros2Inputs(const Ros2Inputs&) = delete;
  Ros2Inputs& operator=(const Ros2Inputs&) = delete;

  bool wait_for_depth_writers(int count, std::chrono::milliseconds timeout) const;
  unsigned long long depth_lost() const;      // as Fast DDS reports it
  unsigned long long depth_rejected() const;
  // Depth frames paired with their amplitude, gone on without one, and amplitude images never taken.
  uint64_t amplitude_paired() const;
  uint64_t amplitude_missing() const;
  uint64_t amplitude_unmatched() const;
  bool wait_for_amplitude_writers(int count, std::chrono::milliseconds timeout) const;  // false without the topic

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
