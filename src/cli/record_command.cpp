// `glassfuse record DIR`: write the FusedDepth stream as a result folder (docs/dataset.md);
// `--mcap FILE`: also (or only) the inputs and output as ROS 2 messages in an MCAP file (docs/ros.md).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>
#include <unordered_set>

#include "commands.hpp"
#include "dds_options.hpp"
#include "glassfuse/components/mapper_parameters.hpp"
#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds_tools/fused_recorder.hpp"
#include "glassfuse/dds_tools/map_recorder.hpp"
#include "glassfuse/dds_tools/mcap_recorder.hpp"
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/dataset_id.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/ros/mcap_writer.hpp"
#include "ros2_options.hpp"

namespace glassfuse::cli {

namespace {

// record --dataset DS: the recording names DS (RESULT/dataset_id) only if every row's seq, which
// replay sets to the dataset index, is a frame index of DS; otherwise it names none and says why.
// The id is not on the wire: DS is the user's word, checked as far as the rows allow.
struct RecordedDataset {
  std::string dir, id;
  std::unordered_set<int64_t> indices;
};

RecordedDataset recorded_dataset(const std::string& dir) {
  const io::Dataset dataset = io::Dataset::open(dir);
  io::require_depth_frames(dataset, "record --dataset");
  RecordedDataset out{dir, io::dataset_id(dataset), {}};
  for (const auto& f : dataset.frames()) out.indices.insert(f.index);
  return out;
}

// Writes DIR/dataset_id when every row belongs to the dataset; returns the rows that do not.
size_t name_recorded_dataset(const std::string& result_dir, const RecordedDataset& dataset) {
  size_t foreign = 0;
  int64_t first_foreign = -1;
  for (const io::ResultFrame& row : io::read_result(result_dir)) {
    if (row.seq < 0 || dataset.indices.count(row.seq) == 0) {
      if (foreign++ == 0) first_foreign = row.seq;
    }
  }
  if (foreign == 0) {
    io::write_dataset_id(result_dir, dataset.id);
    std::cout << "named dataset " << dataset.dir << " (" << dataset.id << ") in " << result_dir << "/" << io::kDatasetIdFile << "\n";
  } else {
    std::cerr << "record: " << foreign << " frames have a seq that is no frame index of " << dataset.dir << " (the first: "
              << first_foreign << "): this is not a recording of it, so " << result_dir << " names no dataset\n";
  }
  return foreign;
}

}  // namespace

void add_record_command(CLI::App& app) {
  struct Options {
    DdsOptions dds;
    Ros2Options ros2;
    std::string dir, topic = ComponentParameters{}.fused_topic, map_topic = ComponentParameters{}.map_topic;
    std::string mcap, mcap_compression = "zstd", dataset;
    std::string depth_topic = ComponentParameters{}.depth_topic, range_topic = ComponentParameters{}.range_topic;
    std::string pose_topic = ComponentParameters{}.pose_topic, octomap_topic = MapperParameters{}.octomap_topic;
    std::string diagnostics_topic = ComponentParameters{}.diagnostics_topic;
    int count = 0;
    double duration_s = 0, idle_s = 0;
    bool overwrite = false, compressed = false, quiet_loss = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("record", "Record the FusedDepth stream into a result folder (fused/, mask/, frames.csv)");
  cmd->add_option("dir", o->dir, "Result folder to write (created; must be new or empty, see --overwrite); optional with --mcap");
  add_overwrite_flag(*cmd, o->overwrite);
  cmd->add_option("--mcap", o->mcap, "Also write inputs and output as ROS 2 messages (CDR) into this MCAP file (must not exist, see --overwrite)");
  cmd->add_option("--mcap-compression", o->mcap_compression, "MCAP chunk compression: none, zstd or lz4")
      ->check(CLI::IsMember({"none", "zstd", "lz4"}))
      ->capture_default_str();
  cmd->add_option("--depth-topic", o->depth_topic, "DepthFrame topic recorded into the MCAP file")->capture_default_str();
  cmd->add_option("--range-topic", o->range_topic, "Range topic recorded into the MCAP file")->capture_default_str();
  cmd->add_option("--pose-topic", o->pose_topic, "PoseStamped topic recorded into the MCAP file as /tf (world -> camera)")
      ->capture_default_str();
  cmd->add_option("--diagnostics-topic", o->diagnostics_topic,
                  "Diagnostics topic (node and mapper), recorded into the MCAP file as diagnostic_msgs/DiagnosticArray on /diagnostics")
      ->capture_default_str();
  cmd->add_option("--octomap-topic", o->octomap_topic,
                  "The mapper's OctomapBinary topic, recorded into the MCAP file as octomap_msgs/Octomap and voxel markers")
      ->capture_default_str();
  o->dds.add_to(*cmd);
  o->ros2.add_to(*cmd, false, true);
  cmd->add_option("--topic", o->topic, "FusedDepth topic (with --compressed: the compressed topic)")->capture_default_str();
  cmd->add_flag("--compressed", o->compressed,
                "Record the compressed radio-link stream (CompressedFusedDepth on " +
                    ComponentParameters{}.compressed_topic + " unless --topic is given)");
  cmd->add_option("--dataset", o->dataset,
                  "The dataset being replayed: DIR then names it (DIR/dataset_id) if every frame's seq is one of its "
                  "indices, so eval/export/map check the recording against their --dataset like a processed result")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--no-loss-lines", o->quiet_loss, "No once-a-second received/missing/late line while recording");
  cmd->add_option("--map-topic", o->map_topic,
                  "GlassMap topic; the newest map is kept as DIR/map.yaml, and every one goes into the MCAP file as markers")
      ->capture_default_str();
  cmd->add_option("--count", o->count, "Stop after this many frames (0 = until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds")->check(CLI::NonNegativeNumber);
  cmd->add_option("--idle", o->idle_s, "Stop when nothing arrived for this many seconds after the first frame")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] {
    install_stop_handler();  // before anything exists: a signal during start-up must not kill us
    if (o->dir.empty() && o->mcap.empty()) throw CLI::ValidationError("record", "give a result folder DIR, --mcap FILE or both");
    if (o->compressed && !o->mcap.empty()) {
      throw CLI::ValidationError("record", "--compressed records DIR from the radio link; --mcap records the raw topics: use one");
    }
    const auto ros2 = o->ros2.selected(o->dds.node_namespace);
    std::optional<RecordedDataset> dataset;
    if (!o->dataset.empty()) {
      if (o->dir.empty()) throw CLI::ValidationError("--dataset", "names the dataset of the result folder DIR: give DIR");
      if (ros2) throw CLI::ValidationError("--dataset", "needs glassfuse's own stream: ROS 2 messages carry no seq to check");
      dataset = recorded_dataset(o->dataset);  // a malformed dataset is refused before DIR exists
    }
    if (ros2 && (o->compressed || o->topic != ComponentParameters{}.fused_topic)) {
      throw CLI::ValidationError("record", "--ros2 records the ROS 2 topics (names by --ros2-fused, --ros2-mask, "
                                           "--ros2-detections); --compressed and --topic are for glassfuse's own");
    }
    // The folder is sealed when recording ends; a failure before the first frame removes it.
    std::unique_ptr<io::OutputFolder> output;
    if (!o->dir.empty()) {
      const std::vector<std::string> inputs = o->dataset.empty() ? std::vector<std::string>{} : std::vector<std::string>{o->dataset};
      output = std::make_unique<io::OutputFolder>(o->dir, inputs, o->overwrite);
    }
    if (!o->mcap.empty()) {
      io::check_output_file(o->mcap, o->dir.empty() ? std::vector<std::string>{} : std::vector<std::string>{o->dir}, o->overwrite,
                            ros::written_by_glassfuse);
    }
    dds::Participant participant(o->dds.transport("glassfuse_record"));
    const bool default_topic = o->topic == ComponentParameters{}.fused_topic;
    const std::string topic = ros2 ? ros2->fused : o->compressed && default_topic ? ComponentParameters{}.compressed_topic : o->topic;
    std::unique_ptr<dds_tools::FusedRecorder> folder;
    std::unique_ptr<dds_tools::MapRecorder> map_recorder;
    if (!o->dir.empty()) {
      dds_tools::FusedSubscriptionOptions source{o->dds.topic(topic), o->compressed, true};
      source.ros2 = ros2;
      source.node_namespace = o->dds.node_namespace;
      folder = std::make_unique<dds_tools::FusedRecorder>(participant, source, o->dir);
      map_recorder = std::make_unique<dds_tools::MapRecorder>(participant, o->dds.topic(o->map_topic), o->dir);
      output->commit();  // a valid (empty) result from here on: never removed, whatever follows
    }
    std::unique_ptr<dds_tools::McapRecorder> mcap;
    if (!o->mcap.empty()) {
      dds_tools::McapRecorderTopics sources{o->dds.topic(o->depth_topic), o->dds.topic(o->range_topic), o->dds.topic(o->topic)};
      sources.ros2 = ros2;
      sources.node_namespace = o->dds.node_namespace;
      sources.pose = o->dds.topic(o->pose_topic);  // (the ROS 2 wire: its pose topic, by --ros2-pose)
      sources.map = o->dds.topic(o->map_topic);
      sources.octomap = o->dds.topic(o->octomap_topic);
      sources.diagnostics = o->dds.topic(o->diagnostics_topic);
      mcap = std::make_unique<dds_tools::McapRecorder>(participant, sources, o->mcap,
                                                       ros::parse_mcap_compression(o->mcap_compression),
                                                       ros2 ? *ros2 : ros::Ros2Topics{});
    }
    const auto recorded = [&] { return folder ? folder->recorded() : mcap->fused_frames(); };
    std::cout << "recording into " << (o->dir.empty() ? o->mcap : o->dir) << " (Ctrl-C to stop)" << std::endl;
    const auto start = std::chrono::steady_clock::now();
    auto last_change = start;
    auto next_loss_line = start + std::chrono::seconds(1);
    size_t last_count = 0;
    while (!stop_requested().load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto now = std::chrono::steady_clock::now();
      const size_t n = recorded();
      if (folder && !o->quiet_loss && now >= next_loss_line) {
        next_loss_line += std::chrono::seconds(1);
        const auto interval = folder->take_loss_interval();
        if (interval.received > 0 || interval.missing != 0) {
          std::cout << "loss: " << dds_tools::describe_interval(interval) << " | "
                    << dds_tools::describe_loss(folder->loss()) << std::endl;
        }
      }
      if (n != last_count) {
        last_count = n;
        last_change = now;
      }
      if (o->count > 0 && n >= static_cast<size_t>(o->count)) break;
      if (o->duration_s > 0 && now - start >= std::chrono::duration<double>(o->duration_s)) break;
      if (o->idle_s > 0 && n > 0 && now - last_change >= std::chrono::duration<double>(o->idle_s)) break;
    }
    size_t foreign = 0;
    if (folder) {
      folder->close();
      if (dataset) foreign = name_recorded_dataset(o->dir, *dataset);
      std::cout << "recorded " << folder->recorded() << " frames into " << o->dir << " (" << folder->refused()
                << " malformed refused, " << folder->not_written() << " not_written; " << folder->runs() << "); "
                << map_recorder->received() << " map updates kept as map.yaml\n"
                << "loss on " << (ros2 ? topic : o->dds.topic(topic)) << ": " << dds_tools::describe_loss(folder->loss()) << "\n";
      output->commit();  // seals the manifest with what the run wrote
    }
    if (mcap) {
      mcap->close();
      std::cout << "recorded " << mcap->fused_frames() << " fused frames, " << mcap->depth_frames() << " depth frames, "
                << mcap->ranges() << " ranges, " << mcap->poses() << " poses and " << mcap->maps() << " maps into " << o->mcap;
      if (mcap->octomaps() > 0) std::cout << " (and " << mcap->octomaps() << " occupancy maps)";
      if (mcap->diagnostics() > 0) std::cout << " (and " << mcap->diagnostics() << " diagnostics)";
      if (mcap->poses_refused() > 0) std::cout << " (" << mcap->poses_refused() << " invalid poses not written)";
      if (mcap->octomaps_refused() > 0) std::cout << " (" << mcap->octomaps_refused() << " unreadable occupancy maps not written)";
      if (mcap->amplitude_frames() > 0) std::cout << " (" << mcap->amplitude_frames() << " with their amplitude image)";
      if (mcap->images_refused() > 0) {
        std::cout << " (" << mcap->images_refused() << " depth images without a fitting CameraInfo not written)";
      }
      std::cout << "\n";
    }
    if (folder && folder->not_written() > 0) {
      std::cerr << "record: " << folder->not_written() << " frames received but not written (last error: "
                << folder->not_written_reason() << ")\n";
      throw CLI::RuntimeError(1);
    }
    if (foreign > 0) throw CLI::RuntimeError(1);
  });
}

}  // namespace glassfuse::cli
