#pragma once
// A dataset folder (and optionally a result folder of it) -> an MCAP file with ROS 2 schemas:
// depth as sensor_msgs/Image 16UC1, a CameraInfo per frame, the amplitude (when the dataset has one) as
// sensor_msgs/Image mono16 on its own topic, sonar as sensor_msgs/Range, the poses (poses.csv) as
// /tf transforms world -> camera, and the result's fused depth, mask, detections (the mask's regions,
// glassfuse_msgs/GlassDetections) and pane map (RESULT/map.yaml, a MarkerArray). A channel is
// declared only for a stream that has messages. Log times are the dataset's stamps, so `glassfuse
// import` gives the dataset back. A result naming another dataset (RESULT/dataset_id) is refused
// unless `force_pair`.
// A topic of `topics` that is empty is named as in the bag the dataset was imported from
// (dataset.yaml `bag:`), else by Ros2Topics' default; every stream's header.frame_id and the
// Range's radiation_type are the bag's when the dataset has them (a round trip import -> export
// keeps them), else `topics.frame_id` / `sonar_frame_id` and ULTRASOUND.
#include <functional>
#include <string>
#include <vector>

#include "glassfuse/io/map_file.hpp"
#include "glassfuse/ros/mcap_writer.hpp"
#include "glassfuse/ros/ros2_topics.hpp"
#include "glassfuse/scene/scene_messages.hpp"

namespace glassfuse::ros {

// An occupancy map to add (export --occupancy FILE.bt), written once at the last frame's stamp as
// /glassfuse/octomap (octomap_msgs/Octomap, binary) and /glassfuse/occupancy (a CUBE_LIST of `voxels`).
struct ExportOccupancy {
  std::string binary_data;  // OcTree::writeBinaryData
  double resolution = 0;    // leaf size, m
  std::vector<scene::SceneVoxel> voxels;
};

struct ExportSummary {
  size_t frames = 0, sonar = 0, results = 0, amplitude = 0, poses = 0, detections = 0, panes = 0, voxels = 0;
  uint64_t messages = 0;
};

ExportSummary export_dataset_mcap(const std::string& dataset_dir, const std::string& result_dir,
                                  const std::string& mcap_path, McapCompression compression,
                                  const Ros2Topics& topics = {}, const std::function<void(size_t, size_t)>& progress = {},
                                  bool force_pair = false, const ExportOccupancy* occupancy = nullptr);

// The scene channels' names for these ROS topics: the detections topic and the frame ids are the
// topics' own; /tf, the pane map and the rest keep scene::SceneNames' defaults.
scene::SceneNames scene_names(const Ros2Topics& topics);
// map.yaml's panes as the pane map draws them (source "flight": map.yaml keeps no prior flag).
std::vector<scene::ScenePane> scene_panes(const io::MapFile& map);

}  // namespace glassfuse::ros
