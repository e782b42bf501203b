#pragma once
// What is inside a recording, without importing it: a ROS bag's topics, types, message counts and
// time span (as `rosbag info` / `ros2 bag info` print them), or a dataset or result folder's frames,
// span, camera, sonar, poses, truth and what made it. The library behind `glassfuse info`.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "glassfuse/io/dataset.hpp"

namespace glassfuse::info {

struct TopicSummary {
  std::string name, type;       // type in ROS 2 spelling (sensor_msgs/msg/Image), as the readers give it
  uint64_t messages = 0;        // counted by reading every message
  uint64_t stated = 0;          // what the file's own index states (0 when it states nothing)
  int64_t first_ns = 0, last_ns = 0;  // receive ("bag") time of the first and last message
};

struct BagSummary {
  std::string path, format;     // format: "ROS 1 bag", "rosbag2 sqlite3", "MCAP"
  uint64_t bytes = 0;
  std::vector<TopicSummary> topics;  // sorted by name
  uint64_t messages = 0;
  int64_t start_ns = 0, end_ns = 0;  // over all messages; 0/0 for a bag without messages
  std::string damage;                // why reading stopped early (counts are then up to there), or empty
};

// Reads every message once (counts and times are exact, also for a bag without an index).
// `progress` (optional) gets 0..1 as the file is read. Throws ros::BagError for a file that is not a bag.
BagSummary summarize_bag(const std::string& path, const std::function<void(double)>& progress = {});

struct Span {
  uint64_t count = 0;
  int64_t first_ns = 0, last_ns = 0;
  double seconds() const { return count < 2 ? 0.0 : static_cast<double>(last_ns - first_ns) * 1e-9; }
  double rate_hz() const { return seconds() > 0 ? static_cast<double>(count - 1) / seconds() : 0.0; }
};

struct DatasetSummary {
  std::string path;
  Span frames;
  int64_t first_index = 0, last_index = 0;
  io::DatasetInfo info;                       // camera, depth unit, sonar limits (dataset.yaml)
  Span sonar;
  uint64_t sonar_echoes = 0;                  // readings below max_range (the rest are "no echo")
  double nearest_echo_m = 0, farthest_echo_m = 0;
  Span poses;
  uint64_t truth_masks = 0, truth_depths = 0;  // frames with a gt_mask / gt_depth image
  bool truth_table = false, scene = false;     // truth.csv, scene.yaml
  std::string made_by;                         // what the files say made it
};

struct ResultSummary {
  std::string path;
  Span frames;
  uint64_t frames_with_glass = 0, detections = 0;
  uint32_t median_processing_us = 0, max_processing_us = 0;
  bool source_images = false;
  uint64_t runs = 0;                           // a recording's runs (record), 0 for process
  bool map = false;
  uint64_t map_panes = 0, map_confirmed = 0;
  std::string made_by;
};

// Throw io::DatasetError for a malformed folder (as process and eval would refuse it).
DatasetSummary summarize_dataset(const std::string& dir);
ResultSummary summarize_result(const std::string& dir);

// The text `glassfuse info` prints.
std::string bag_text(const BagSummary& bag);
std::string dataset_text(const DatasetSummary& dataset);
std::string result_text(const ResultSummary& result);

// What PATH is: a bag file or rosbag2 folder, a dataset folder (dataset.yaml), a result folder
// (frames.csv with fused/mask), or a folder holding such folders one level down (results/demo).
enum class Kind { bag, dataset, result, parent, unknown };
Kind kind_of(const std::string& path);

// "2023-01-04 14:54:27.275 UTC": a stamp as a person reads it (1e9 ns after 1990 is taken as wall time).
std::string time_text(int64_t stamp_ns);

}  // namespace glassfuse::info
