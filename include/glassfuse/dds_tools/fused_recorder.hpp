#pragma once
// Ground-station side: subscribes FusedDepth and writes it as a result folder (docs/dataset.md),
// frame NNNNNN = the message's seq, so `glassfuse eval --dataset D --result R` scores a recording.
#include <chrono>
#include <memory>
#include <string>

namespace glassfuse::dds {
class Participant;
}

namespace glassfuse::dds_tools {

class FusedRecorder {
 public:
  // `reliable`: the reliable ground-station reader profile (no sample lost while the writer keeps it).
  FusedRecorder(dds::Participant& participant, const std::string& topic, const std::string& dir, bool reliable = true);
  ~FusedRecorder();  // closes the folder (writes frames.csv)

  size_t recorded() const;
  size_t refused() const;  // messages whose sizes did not add up
  bool wait_for_publisher(std::chrono::milliseconds timeout) const;
  bool wait_for(size_t count, std::chrono::milliseconds timeout) const;
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse::dds_tools
