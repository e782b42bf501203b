#include "bench_frames.hpp"

#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/sim/simulator.hpp"

namespace glassfuse::bench {

namespace {

BenchFrame render(const std::string& kind, const std::string& scenario_file, int first, int count,
                  const std::string& preset) {
  const sim::Scenario scenario = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/" + scenario_file);
  const sim::Simulator simulator(scenario);
  const auto sonar = simulator.sonar();
  BenchFrame out{kind, {}, {}, preset};
  for (int i = first; i < first + count; ++i) {
    const sim::SimulatedFrame f = simulator.render(i);
    out.frames.push_back({f.depth_mm, cv::Mat(), simulator.intrinsics(), f.stamp_ns});
    // The newest reading at or before the frame, restamped to it (the benchmark is not about age).
    SonarReading reading;
    for (const auto& s : sonar) {
      if (s.stamp_ns <= f.stamp_ns) reading.range_m = s.range_m;
    }
    reading.stamp_ns = f.stamp_ns;
    out.sonar.push_back(reading);
  }
  return out;
}

}  // namespace

const std::vector<BenchFrame>& bench_frames(int count) {
  static const std::vector<BenchFrame> frames = {
      render("clear_glass", "head_on_clear.yaml", 20, count, "preset1"),
      render("cluttered", "head_on_background.yaml", 20, count, "preset3"),
      render("no_glass", "no_glass_room.yaml", 20, count, "preset3"),
  };
  return frames;
}

}  // namespace glassfuse::bench
