#pragma once
// The three kinds of frame the benchmarks run on, rendered by the simulator from the shipped
// scenarios: a clear pane with its speckle, a pane with clutter behind it, a room without glass.
#include <string>
#include <vector>

#include "glassfuse/depth_image.hpp"

namespace glassfuse::bench {

struct BenchFrame {
  std::string kind;
  std::vector<DepthFrameView> frames;   // consecutive frames, so the tracker confirms as in flight
  std::vector<SonarReading> sonar;      // one per frame, at its stamp
  std::string preset;
};

// Renders `count` consecutive frames of each kind (once per process; cached).
const std::vector<BenchFrame>& bench_frames(int count = 8);

}  // namespace glassfuse::bench
