#pragma once
// Publishes a dataset's depth frames, sonar readings and poses in stamp order, as the sensors would.
// Stamps are rewritten onto the wall clock (start + scaled offset), so a subscriber's
// "now - stamp" is a true latency; frames and sonar keep their relative timing. If a write holds
// the replay back by more than half a frame period, the rest of the timeline moves on with it
// (counted as a stall) rather than being sent in a burst.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/ros/ros2_topics.hpp"

namespace glassfuse::dds {
class Participant;
}

namespace glassfuse::dds_tools {

struct ReplayOptions {
  double rate_hz = 0;     // frame rate to play at; 0 = the recorded timing
  bool loop = false;      // start again after the last frame (seq keeps counting)
  int wait_for_subscriber_ms = 5000;  // wait for a matched depth reader first; 0 = do not wait
  double max_gap_s = 2.0;  // a larger stamp gap is replayed as one frame period (and counted); 0 = off
  std::string depth_topic = ComponentParameters{}.depth_topic;
  std::string range_topic = ComponentParameters{}.range_topic;
  std::string pose_topic = ComponentParameters{}.pose_topic;  // used when the dataset has poses.csv
  std::optional<ros::Ros2Topics> ros2;  // set: publish on the ROS 2 wire instead (docs/ros2.md)
  std::string node_namespace;           // for relative ROS 2 topic names
  const std::atomic<bool>* stop = nullptr;  // set to end early (e.g. on SIGINT); seen within 50 ms
  std::function<void(uint64_t seq)> on_frame_sent;  // after each frame is written
};

struct ReplayStats {
  uint64_t frames = 0;
  uint64_t sonar = 0;
  uint64_t poses = 0;
  uint64_t write_failures = 0;
  int loops = 0;
  bool subscriber_matched = false;
  uint64_t gaps_skipped = 0;   // stamp gaps above max_gap_s, not slept
  double largest_gap_s = 0;    // the largest of them
  double first_write_ms = 0;   // how long the first frame's write took (a new reader's set-up)
  double slowest_write_ms = 0;
  uint64_t stalls = 0;         // times the replay fell half a frame period behind (a slow write)
  double stalled_s = 0;        // and moved the rest of its timeline on by this much in all
};

// Throws dds::DdsError if the topics cannot be made, io::DatasetError for unreadable images.
ReplayStats replay_dataset(dds::Participant& participant, const io::Dataset& dataset, const ReplayOptions& options);

}  // namespace glassfuse::dds_tools
