#pragma once
// A ground station's subscription to the fused output: the raw FusedDepth topic, the compressed
// radio-link topic (decoded back to FusedDepth) or the ROS 2 wire (fused image, mask and
// detections joined by stamp), with its loss counted from sequence numbers (header seq on the raw
// topic, publish_seq on the compressed one, where decimation leaves no gap; the detections' seq on
// the ROS 2 wire).
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "CompressedFusedDepth.h"
#include "FusedDepth.h"
#include "glassfuse/dds_tools/seq_gap_counter.hpp"
#include "glassfuse/ros/ros2_topics.hpp"

namespace glassfuse::dds {
class Participant;
}

namespace glassfuse::dds_tools {

struct FusedSubscriptionOptions {
  std::string topic;
  bool compressed = false;  // CompressedFusedDepth (profile fused_compressed_reader, always reliable)
  bool reliable = false;    // raw topic: fused_reader_reliable instead of fused_reader
  std::optional<ros::Ros2Topics> ros2 = std::nullopt;  // set: the ROS 2 wire (profile ros2_output_reader), `topic` unused
  std::string node_namespace = "";      // for relative ROS 2 names
};

class FusedSubscription {
 public:
  // Called on the middleware's listener thread with the decoded frame, its size on the wire and the
  // sending writer's GUID (to tell two publishers, or a restarted one, apart).
  using Callback = std::function<void(msg::FusedDepth&& fused, size_t wire_bytes, const std::string& writer_guid)>;

  // Compressed topic only, when given instead of `on_frame`: the message as it came (its loss counted,
  // not decoded: undecodable() stays 0), for a caller that decodes it on a thread of its own.
  using CompressedCallback = std::function<void(msg::CompressedFusedDepth&& compressed, const std::string& writer_guid)>;

  // Throws dds::DdsError if the reader cannot be made.
  FusedSubscription(dds::Participant& participant, const FusedSubscriptionOptions& options, Callback on_frame,
                    CompressedCallback on_compressed = nullptr);
  ~FusedSubscription();  // no callback runs after this

  SeqGapTotals loss() const;
  SeqGapCounter::Interval take_loss_interval();
  size_t undecodable() const;  // compressed messages that did not decode (corrupt, unknown format);
                               // ROS 2 frames whose three parts did not fit together
  bool wait_for_publisher(std::chrono::milliseconds timeout) const;
  // The node's publish time (its DataWriter's source_timestamp, wall clock ns) of the frame being
  // handed to a callback: call from within the callback only. 0 on the ROS 2 wire (three samples).
  int64_t source_timestamp_ns() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse::dds_tools
