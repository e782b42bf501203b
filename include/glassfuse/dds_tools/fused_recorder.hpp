#pragma once
// Ground-station side: subscribes FusedDepth and writes it as a result folder (docs/dataset.md),
// frame NNNNNN = the message's seq, so `glassfuse eval --dataset D --result R` scores a recording.
#include <chrono>
#include <memory>
#include <string>

#include "glassfuse/dds_tools/seq_gap_counter.hpp"

namespace glassfuse::dds {
class Participant;
}

namespace glassfuse::dds_tools {

class FusedRecorder {
 public:
  // `reliable`: the reliable ground-station reader profile (no sample lost while the writer keeps it).
  // `compressed`: `topic` is a CompressedFusedDepth topic (the radio link), decoded before writing.
  FusedRecorder(dds::Participant& participant, const std::string& topic, const std::string& dir, bool reliable = true,
                bool compressed = false);
  ~FusedRecorder();  // closes the folder (writes frames.csv)

  size_t recorded() const;
  size_t refused() const;  // messages whose sizes did not add up
  bool wait_for_publisher(std::chrono::milliseconds timeout) const;
  bool wait_for(size_t count, std::chrono::milliseconds timeout) const;
  // Loss as the sequence numbers show it (fused_subscription.hpp); loss() stays valid after close().
  SeqGapTotals loss() const;
  SeqGapCounter::Interval take_loss_interval();
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse::dds_tools
