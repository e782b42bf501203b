// `glassfuse replay DATASET`: publish a dataset's depth frames and sonar as the sensors would.
#include <iostream>

#include "commands.hpp"
#include "dds_options.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds_tools/dataset_replayer.hpp"
#include "glassfuse/ros/ros2_topics.hpp"
#include "ros2_options.hpp"

namespace glassfuse::cli {

void add_replay_command(CLI::App& app) {
  struct Options {
    DdsOptions dds;
    Ros2Options ros2;
    std::string dataset;
    dds_tools::ReplayOptions replay;
    double wait_s = 5;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("replay", "Publish a dataset's DepthFrames and sonar Ranges at their recorded rate");
  cmd->add_option("dataset", o->dataset, "Dataset folder (docs/dataset.md)")->required()->check(CLI::ExistingDirectory);
  o->dds.add_to(*cmd);
  o->ros2.add_to(*cmd, true, false);
  cmd->add_option("--rate", o->replay.rate_hz, "Frame rate in Hz (default: as recorded; sonar scaled alike)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--loop", o->replay.loop, "Start over after the last frame, until Ctrl-C");
  cmd->add_option("--max-gap", o->replay.max_gap_s,
                  "A stamp gap above this many seconds is reported and replayed as one frame period (0 = sleep it)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--wait", o->wait_s, "Seconds to wait for a subscriber before giving up (0 = start at once)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->callback([o] {
    install_stop_handler();  // Ctrl-C works from the start, also while waiting for a subscriber
    o->replay.stop = &stop_requested();
    const io::Dataset dataset = io::Dataset::open(o->dataset);
    io::require_depth_frames(dataset, "replay");
    dds::Participant participant(o->dds.transport("glassfuse_replay"));
    o->replay.depth_topic = o->dds.topic(o->replay.depth_topic);
    o->replay.range_topic = o->dds.topic(o->replay.range_topic);
    o->replay.pose_topic = o->dds.topic(o->replay.pose_topic);
    o->replay.wait_for_subscriber_ms = static_cast<int>(o->wait_s * 1000);
    o->replay.ros2 = o->ros2.selected(o->dds.node_namespace);
    o->replay.node_namespace = o->dds.node_namespace;
    // What a subscriber must listen to, as the user named it.
    const std::string depth_name = o->replay.ros2 ? o->replay.ros2->depth : o->replay.depth_topic;
    if (o->wait_s > 0) {
      std::cerr << "replay: waiting up to " << o->wait_s << " s for a subscriber on '" << depth_name << "'"
                << std::endl;
    }
    const auto stats = dds_tools::replay_dataset(participant, dataset, o->replay);
    if (!stats.subscriber_matched && stop_requested().load()) {
      std::cerr << "replay: stopped while waiting for a subscriber\n";
      throw CLI::RuntimeError(1);
    }
    if (!stats.subscriber_matched) {
      std::cerr << "replay: no subscriber on '" << depth_name << "' within " << o->wait_s
                << " s (is `glassfuse node" << (o->replay.ros2 ? " --ros2" : "") << "` running on domain "
                << o->dds.domain << "? A node started " << (o->replay.ros2 ? "without" : "with")
                << " --ros2 reads other topics: replay " << (o->replay.ros2 ? "without" : "with") << " --ros2 then)\n";
      throw CLI::RuntimeError(1);
    }
    std::cout << "replayed " << stats.frames << " frames, " << stats.sonar << " sonar readings and " << stats.poses
              << " poses from " << o->dataset
              << " (" << stats.loops << " loop" << (stats.loops == 1 ? "" : "s") << ", " << stats.write_failures
              << " write failures; frame writes: first " << stats.first_write_ms << " ms, slowest "
              << stats.slowest_write_ms << " ms)\n";
    if (stats.stalls > 0) {
      std::cout << "stalled " << stats.stalls << " time" << (stats.stalls == 1 ? "" : "s") << " (a write held the replay back; "
                << stats.stalled_s * 1e3 << " ms in all, the timeline moved on rather than bursting)\n";
    }
    if (stats.gaps_skipped > 0) {
      std::cout << "skipped " << stats.gaps_skipped << " stamp gap" << (stats.gaps_skipped == 1 ? "" : "s")
                << " above --max-gap " << o->replay.max_gap_s << " s (largest " << stats.largest_gap_s << " s)\n";
    }
    if (stats.write_failures > 0) throw CLI::RuntimeError(1);
  });
}

}  // namespace glassfuse::cli
