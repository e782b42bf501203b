#pragma once
// The map tests' flight: a framed pane seen head-on (speckles), then from the side (none), run
// through the pipeline and the map stage as the node runs them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>

#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/map/map_stage.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/sim/simulator.hpp"
#include "glassfuse/sonar_history.hpp"

namespace glassfuse::map_test {

// 12 frames head-on at a framed pane 1.8 m away (speckle: the map confirms it), then the camera
// walks 1 m to the left and turns 30 deg to the right: its perpendicular leaves the pane, so no
// speckle can show; frames 20-29 look at the pane from the side. Nothing lies behind the pane.
inline std::string scenario_yaml(const std::string& extra_objects) {
  return R"(name: map_side_view
seed: 3
frames: 30
rate_hz: 10
trajectory:
  keyframes:
    - {t: 0.0, position: [0, 0, 0.0]}
    - {t: 1.2, position: [0, 0, 0.2]}
    - {t: 2.0, position: [-1.0, 0, 0.2], yaw_deg: 30}
    - {t: 3.0, position: [-1.0, 0, 0.2], yaw_deg: 30}
objects:
  - {type: rectangle, name: floor, centre: [0, 0.9, 1.0], size: [6, 2], pitch_deg: 90}
  - type: wall
    name: wall
    centre: [0, -0.3, 2.0]
    size: [6, 2.6]
    openings:
      - {offset: [0.0, 0.3], size: [1.2, 1.3]}
)" + extra_objects;
}

// A scenario from its YAML text, through the scenario file reader as a user's file would go.
inline sim::Scenario scenario_from_yaml(const std::string& yaml, const std::string& name) {
  // One file per process: CTest runs this binary's tests side by side, and one of them truncating
  // the file while another reads it failed a run ("the scenario must be a map").
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) /
                                     ("glassfuse_map_" + name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << yaml;
  return io::load_scenario(path.string());
}

inline sim::Scenario scenario_with(const std::string& extra_objects, const std::string& name) {
  return scenario_from_yaml(scenario_yaml(extra_objects), name);
}

constexpr int kSideFrom = 20;  // first frame of the side view

// Pipeline + map stage over simulated frames, each from the scene `scene_of(i)` chooses.
struct Flight {
  explicit Flight(const PipelineParameters& params) : pipeline(params), map(params.map) {}

  // Returns the final result of frame i of `simulator` (the pose its odometry reports, or none).
  const PipelineResult& run(const sim::Simulator& simulator, int i, bool with_pose = true) {
    const PipelineResult& speckle = process(simulator, i);
    std::optional<CameraPose> pose;
    if (with_pose) pose = simulator.odometry()[static_cast<size_t>(i)];
    return map.apply(speckle, pipeline.filtered_metres(), view.intrinsics, view.stamp_ns, pose);
  }

  // Frame i through the pipeline alone, with the newest sonar reading at or before its stamp
  // (minus sonar_delay_ns: a reading that old, as a slow sonar driver delivers it).
  const PipelineResult& process(const sim::Simulator& simulator, int i) {
    frame_truth = simulator.render(i);
    auto cached = sonar_of.find(&simulator);
    if (cached == sonar_of.end()) cached = sonar_of.emplace(&simulator, simulator.sonar()).first;
    SonarHistory sonar;
    for (const auto& s : cached->second) {
      if (s.stamp_ns <= frame_truth.stamp_ns - sonar_delay_ns) sonar.push({s.range_m, s.stamp_ns, 0.15, 6.45});
    }
    view.depth = frame_truth.depth_mm;
    view.intrinsics = simulator.intrinsics();
    view.stamp_ns = frame_truth.stamp_ns;
    speckle = &pipeline.process(view, sonar.at_or_before(view.stamp_ns));
    return *speckle;
  }

  Pipeline pipeline;
  MapStage map;
  int64_t sonar_delay_ns = 0;
  sim::SimulatedFrame frame_truth;
  DepthFrameView view;                       // the last frame's input
  const PipelineResult* speckle = nullptr;  // the pipeline's own result of the last frame
  std::map<const sim::Simulator*, std::vector<sim::SonarSample>> sonar_of;  // a flight's sonar, once
};

inline int count_source(const PipelineResult& r, DetectionSource source) {
  int n = 0;
  for (const auto& d : r.detections) n += d.source == source ? 1 : 0;
  return n;
}

}  // namespace glassfuse::map_test
