#pragma once
// Ground-station side: subscribes FusedDepth and writes it as a result folder (docs/dataset.md).
// Rows are numbered by the recorder (NNNNNN = arrival order); each row carries the message's seq
// (which `replay` sets to the dataset index, so `glassfuse eval --dataset D --result R` scores a
// recording), its run (RunTracker: a seq restart or another writer) and the writer's GUID. The
// folder is crash-safe (io::ResultWriter): kill -9 at any moment leaves a readable result.
#include <chrono>
#include <memory>
#include <string>

#include "glassfuse/dds_tools/fused_subscription.hpp"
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
  // Any source FusedSubscription reads, e.g. the ROS 2 wire.
  FusedRecorder(dds::Participant& participant, const FusedSubscriptionOptions& source, const std::string& dir);
  ~FusedRecorder();  // closes the folder

  size_t recorded() const;
  size_t refused() const;  // malformed messages: their sizes did not add up
  // Well-formed frames lost to I/O (a full disk, a vanished folder), and the last such error.
  size_t not_written() const;
  std::string not_written_reason() const;
  std::string runs() const;  // RunTracker::summary(), e.g. "2 runs (2 writers)"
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
