#pragma once
// A dataset folder (and optionally a result folder of it) -> an MCAP file with ROS 2 schemas:
// depth as sensor_msgs/Image 16UC1, a CameraInfo per frame, the amplitude (when the dataset has one) as
// sensor_msgs/Image mono16 on its own topic, sonar as sensor_msgs/Range, and the
// result's fused depth and mask. Log times are the dataset's stamps, so `glassfuse import` gives
// the dataset back. A result naming another dataset (RESULT/dataset_id) is refused unless
// `force_pair`. A topic of `topics` that is empty is named as in the bag the dataset was imported
// from (dataset.yaml `bag:`), else by Ros2Topics' default; every stream's header.frame_id and the
// Range's radiation_type are the bag's when the dataset has them (a round trip import -> export
// keeps them), else `topics.frame_id` / `sonar_frame_id` and ULTRASOUND.
#include <functional>
#include <string>

#include "glassfuse/ros/mcap_writer.hpp"
#include "glassfuse/ros/ros2_topics.hpp"

namespace glassfuse::ros {

struct ExportSummary {
  size_t frames = 0, sonar = 0, results = 0, amplitude = 0;
  uint64_t messages = 0;
};

ExportSummary export_dataset_mcap(const std::string& dataset_dir, const std::string& result_dir,
                                  const std::string& mcap_path, McapCompression compression,
                                  const Ros2Topics& topics = {}, const std::function<void(size_t, size_t)>& progress = {},
                                  bool force_pair = false);

}  // namespace glassfuse::ros
