#pragma once
// Ground-station side: subscribes the node's inputs (DepthFrame, Range) and output (FusedDepth)
// and writes them as ROS 2 messages into an MCAP file (Foxglove opens it; `glassfuse import` reads
// it back): depth + CameraInfo per frame, the amplitude (mono16, when a frame has one) on its own
// topic, Range, fused depth and glass mask as sensor_msgs/Image; and the scene (src/scene): each
// frame's detections, the poses as /tf, the node's pane map and the mapper's octree as markers, when their topics are
// given. A channel is declared with its first message: a stream that sent nothing has none.
// Log time = when the message arrived here, publish time = its header stamp.
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "glassfuse/ros/mcap_writer.hpp"
#include "glassfuse/ros/ros2_topics.hpp"

namespace glassfuse::dds {
class Participant;
}

namespace glassfuse::dds_tools {

struct McapRecorderTopics {
  std::string depth, range, fused;  // the DDS topics to subscribe (namespace applied)
  std::string pose = "", map = "";  // PoseStamped (-> /tf) and GlassMap (-> the pane map); "" = not subscribed
  std::string octomap = "";         // the mapper's OctomapBinary (-> Octomap + occupied voxels); "" = not subscribed
  std::string diagnostics = "";     // Diagnostics (-> diagnostic_msgs/DiagnosticArray on /diagnostics); "" = not subscribed
  // Set: subscribe the ROS 2 wire instead (docs/ros2.md): the camera's Image + CameraInfo, the
  // Range, and the node's three output topics joined by stamp. `depth`, `range`, `fused` unused.
  std::optional<ros::Ros2Topics> ros2 = std::nullopt;
  std::string node_namespace = "";  // for relative ROS 2 names
};

class McapRecorder {
 public:
  McapRecorder(dds::Participant& participant, const McapRecorderTopics& topics, const std::string& path,
               ros::McapCompression compression = ros::McapCompression::zstd, const ros::Ros2Topics& names = {});
  ~McapRecorder();  // closes the file

  // True once each of the three readers (and the pose, map, octomap and diagnostics readers, when subscribed) has matched a
  // writer (discovery is asynchronous on both sides).
  bool wait_for_publishers(std::chrono::milliseconds timeout) const;
  size_t depth_frames() const;
  size_t ranges() const;
  size_t fused_frames() const;
  size_t amplitude_frames() const;
  size_t poses() const;          // written as transforms
  size_t poses_refused() const;  // not finite or quaternion off unit (map_messages::read_pose): not written
  size_t maps() const;           // GlassMaps written as pane-map markers
  size_t octomaps() const;       // OctomapBinary messages written as Octomap and voxel markers
  size_t octomaps_refused() const;  // their data did not read as an octree: not written
  size_t diagnostics() const;       // Diagnostics written as DiagnosticArray  // depth frames that carried an amplitude (written on names.amplitude)
  // ROS 2 wire: images that arrived before any CameraInfo, or unlike it in size (not written).
  size_t images_refused() const;
  void close();  // writes the summary and renames FILE.part onto FILE

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse::dds_tools
