#include <filesystem>

#include "glassfuse/io/frame_truth.hpp"
#include "glassfuse/io/scene_file.hpp"
#include "glassfuse/sim/simulator.hpp"
#include "glassfuse/tools/offline.hpp"

namespace glassfuse::tools {

size_t simulate_to_dataset(const sim::Scenario& scenario, const std::string& out_dir, const Progress& progress) {
  const sim::Simulator simulator(scenario);
  io::DatasetInfo info;
  info.width = scenario.camera.width;
  info.height = scenario.camera.height;
  info.intrinsics = simulator.intrinsics();
  info.depth_scale = 0.001;
  info.sonar_min_range = scenario.sonar.min_range_m;
  info.sonar_max_range = scenario.sonar.max_range_m;
  info.sonar_field_of_view = scenario.sonar.field_of_view_rad;
  io::DatasetWriter writer(out_dir, info);
  std::vector<sim::FrameTruth> truth;
  for (int i = 0; i < simulator.frame_count(); ++i) {
    const sim::SimulatedFrame frame = simulator.render(i);
    writer.add_frame(i, frame.stamp_ns, frame.depth_mm, frame.gt_mask, frame.gt_depth_mm, frame.amplitude);
    truth.push_back(frame.truth);
    if (progress) progress(static_cast<size_t>(i) + 1, static_cast<size_t>(simulator.frame_count()));
  }
  for (const auto& s : simulator.sonar()) writer.add_sonar(s.stamp_ns, s.range_m);
  for (const auto& pose : simulator.odometry()) writer.add_pose(pose);
  writer.close();
  io::write_frame_truth(out_dir, truth);
  // The surfaces as drawn, for scoring occupancy maps (docs/mapping.md).
  io::write_scene((std::filesystem::path(out_dir) / "scene.yaml").string(), scenario.objects);
  return static_cast<size_t>(simulator.frame_count());
}

}  // namespace glassfuse::tools
