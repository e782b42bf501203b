#pragma once
// Publishes a dataset's depth frames, sonar readings and poses in stamp order, as the sensors would.
// Stamps are rewritten onto the wall clock (start + scaled offset), so a subscriber's
// "now - stamp" is a true latency; frames and sonar keep their relative timing.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/io/dataset.hpp"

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
};

// Throws dds::DdsError if the topics cannot be made, io::DatasetError for unreadable images.
ReplayStats replay_dataset(dds::Participant& participant, const io::Dataset& dataset, const ReplayOptions& options);

}  // namespace glassfuse::dds_tools
