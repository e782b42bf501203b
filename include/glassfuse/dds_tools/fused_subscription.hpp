#pragma once
// A ground station's subscription to the fused output: the raw FusedDepth topic or the compressed
// radio-link topic (decoded back to FusedDepth), with its loss counted from sequence numbers
// (header seq on the raw topic, publish_seq on the compressed one, where decimation leaves no gap).
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "FusedDepth.h"
#include "glassfuse/dds_tools/seq_gap_counter.hpp"

namespace glassfuse::dds {
class Participant;
}

namespace glassfuse::dds_tools {

struct FusedSubscriptionOptions {
  std::string topic;
  bool compressed = false;  // CompressedFusedDepth (profile fused_compressed_reader, always reliable)
  bool reliable = false;    // raw topic: fused_reader_reliable instead of fused_reader
};

class FusedSubscription {
 public:
  // Called on the middleware's listener thread with the decoded frame, its size on the wire and the
  // sending writer's GUID (to tell two publishers, or a restarted one, apart).
  using Callback = std::function<void(msg::FusedDepth&& fused, size_t wire_bytes, const std::string& writer_guid)>;

  // Throws dds::DdsError if the reader cannot be made.
  FusedSubscription(dds::Participant& participant, const FusedSubscriptionOptions& options, Callback on_frame);
  ~FusedSubscription();  // no callback runs after this

  SeqGapTotals loss() const;
  SeqGapCounter::Interval take_loss_interval();
  size_t undecodable() const;  // compressed messages that did not decode (corrupt, unknown format)
  bool wait_for_publisher(std::chrono::milliseconds timeout) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse::dds_tools
