#pragma once
// A dataset's frames as the node receives them: each depth frame with the newest sonar reading
// at or before its stamp (what the sonar said up to then has "arrived"). Shared by every offline
// job that runs the pipeline (process, calibrate-speckle).
#include <optional>

#include "glassfuse/depth_image.hpp"
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/sonar_history.hpp"

namespace glassfuse::tools {

class DatasetFeed {
 public:
  explicit DatasetFeed(const io::Dataset& dataset) : dataset_(dataset) {}

  // Frames must be asked for in order, from 0.
  DepthFrameView frame(size_t i) {
    const auto& sonar = dataset_.sonar();
    const int64_t stamp = dataset_.frames()[i].stamp_ns;
    while (next_sonar_ < sonar.size() && sonar[next_sonar_].stamp_ns <= stamp) {
      history_.push(dataset_.sonar_reading(sonar[next_sonar_++]));
    }
    DepthFrameView view;
    view.depth = dataset_.load_depth(i);
    view.amplitude = dataset_.load_amplitude(i);  // empty when the dataset has none
    view.intrinsics = dataset_.info().intrinsics;
    view.stamp_ns = stamp;
    return view;
  }
  // The reading for the frame last returned by frame().
  std::optional<SonarReading> sonar_at(int64_t stamp_ns) const { return history_.at_or_before(stamp_ns); }

 private:
  const io::Dataset& dataset_;
  SonarHistory history_;
  size_t next_sonar_ = 0;
};

}  // namespace glassfuse::tools
