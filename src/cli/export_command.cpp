// `glassfuse export DATASET --mcap FILE [--result RESULT]`: a dataset (and its result) as an MCAP file.
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "glassfuse/dds_tools/scene_conversion.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"
#include "glassfuse/ros/dataset_export.hpp"
#include "progress.hpp"

namespace glassfuse::cli {

void add_export_command(CLI::App& app) {
  struct Options {
    std::string dataset, result, mcap, compression = "zstd", occupancy;
    bool overwrite = false, force_pair = false;
    ros::Ros2Topics topics;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("export", "Write a dataset (and a result of it) as an MCAP file with ROS 2 messages, for Foxglove");
  cmd->add_option("dataset", o->dataset, "Dataset folder (docs/dataset.md)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--mcap", o->mcap, "MCAP file to write (must not exist, see --overwrite)")->required();
  cmd->add_flag("--overwrite", o->overwrite, "Replace an existing MCAP file that glassfuse wrote (never another file)");
  cmd->add_flag("--force-pair", o->force_pair, "Use a result that names another dataset (RESULT/dataset_id) anyway");
  cmd->add_option("--result", o->result, "Result folder of `process` or `record` to add: fused depth, mask, detections and its map.yaml as the pane map")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--occupancy", o->occupancy,
                  "OctoMap .bt file (e.g. `map --out`'s fused.bt) to add as /glassfuse/octomap and occupied-voxel markers")
      ->check(CLI::ExistingFile);
  cmd->add_option("--compression", o->compression, "Chunk compression: none, zstd or lz4")
      ->check(CLI::IsMember({"none", "zstd", "lz4"}))
      ->capture_default_str();
  cmd->add_option("--depth-topic", o->topics.depth, "sensor_msgs/Image topic of the depth (default: the bag's, for an imported dataset)")->capture_default_str();
  cmd->add_option("--camera-info-topic", o->topics.camera_info, "sensor_msgs/CameraInfo topic (default: the bag's, for an imported dataset)")->capture_default_str();
  cmd->add_option("--range-topic", o->topics.range, "sensor_msgs/Range topic (default: the bag's, for an imported dataset)")->capture_default_str();
  cmd->add_option("--amplitude-topic", o->topics.amplitude,
                  "sensor_msgs/Image (mono16) topic of the amplitude, when the dataset has an amplitude column")
      ->capture_default_str();
  cmd->callback([o, cmd] {
    // A topic not given is the bag's for an imported dataset (its dataset.yaml `bag:`), else the default.
    const std::pair<const char*, std::string*> named[] = {{"--depth-topic", &o->topics.depth},
                                                          {"--camera-info-topic", &o->topics.camera_info},
                                                          {"--range-topic", &o->topics.range},
                                                          {"--amplitude-topic", &o->topics.amplitude}};
    for (const auto& [option, topic] : named) {
      if (cmd->count(option) == 0) topic->clear();
    }
    io::check_output_file(o->mcap, {o->dataset, o->result}, o->overwrite, ros::written_by_glassfuse);
    std::optional<ros::ExportOccupancy> occupancy;
    if (!o->occupancy.empty()) {  // read whole before anything is written: a bad .bt makes no MCAP file
      occupancy::BtFile bt = occupancy::read_bt_file(o->occupancy);
      occupancy.emplace();
      occupancy->voxels = dds_tools::scene_voxels(bt.binary_data, bt.resolution);
      occupancy->binary_data = std::move(bt.binary_data);
      occupancy->resolution = bt.resolution;
    }
    ProgressBar bar("export");
    const auto s = ros::export_dataset_mcap(o->dataset, o->result, o->mcap, ros::parse_mcap_compression(o->compression),
                                            o->topics, std::ref(bar), o->force_pair, occupancy ? &*occupancy : nullptr);
    std::cout << "exported " << s.frames << " frames, " << s.sonar << " sonar readings, " << s.results << " results, "
              << s.amplitude << " amplitude images, " << s.poses << " poses, " << s.detections << " detections, "
              << s.panes << " map panes, " << s.voxels << " occupied voxels ("
              << s.messages << " messages) -> " << o->mcap << "\n";
  });
}

}  // namespace glassfuse::cli
