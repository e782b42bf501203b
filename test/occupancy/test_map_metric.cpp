// The map metric against a scene, and `glassfuse map`'s job end to end on a simulated flight: a pane
// in front of a wall maps in the fused map only; a frame without a pose is skipped and counted.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/pipeline_parameters.hpp"
#include "glassfuse/io/scene_file.hpp"
#include "glassfuse/occupancy/map_metric.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"
#include "glassfuse/tools/occupancy_build.hpp"
#include "glassfuse/tools/offline.hpp"
#include "glassfuse/tools/suite.hpp"

namespace glassfuse {
namespace {

namespace fs = std::filesystem;
using occupancy::OccupancyMap;
using occupancy::SurfaceReference;

const CameraIntrinsics kIntrinsics{150.0, 150.0, 79.5, 59.5};

sim::SceneObject rectangle(const Eigen::Vector3d& centre, double w, double h, sim::Material material) {
  sim::SceneObject o;
  o.centre = centre;
  o.size = Eigen::Vector3d(w, h, 0);
  o.material = material;
  return o;
}

TEST(MapMetric, AMapOfTheWallCoversItAndAFloatingBlobIsFalseOccupancy) {
  // A wall at z = 2 m filling the view, as the camera at the origin sees it.
  const std::vector<sim::SceneObject> scene{rectangle({0, 0, 2.0}, 4, 3, sim::Material::kOpaque)};
  SurfaceReference reference(scene, 0.05);
  reference.observe(kIntrinsics, 160, 120, CameraPose{}, 4.0);
  EXPECT_GT(reference.seen_cells(), 1000u);
  OccupancyMap map;
  const cv::Mat wall(120, 160, CV_32FC1, cv::Scalar(2.0f));
  occupancy::OccupancyParams p;
  p.stride = 1;
  OccupancyMap dense(p);
  dense.integrate(wall, cv::Mat(), kIntrinsics, CameraPose{});
  const auto s = reference.score(dense);
  EXPECT_EQ(s.glass_cells, 0u);
  EXPECT_GT(s.opaque_coverage(), 0.95);
  EXPECT_EQ(s.false_occupied, 0u);
  // A blob 0.5 m before the wall: every one of its cells is false occupancy.
  cv::Mat blob = wall.clone();
  blob(cv::Rect(70, 50, 20, 20)).setTo(1.5f);
  OccupancyMap with_blob(p);
  with_blob.integrate(blob, cv::Mat(), kIntrinsics, CameraPose{});
  const auto b = reference.score(with_blob);
  EXPECT_GT(b.false_occupied, 10u);
  EXPECT_LT(b.false_occupied, 100u);
  EXPECT_NEAR(reference.distance_to_surface({0, 0, 1.5}), 0.5, 1e-9);
  EXPECT_NEAR(reference.distance_to_surface({3.0, 0, 2.0}), 1.0, 1e-9) << "beyond the edge: to the edge";
}

TEST(MapMetric, AHiddenSurfaceIsNotCountedAsSeen) {
  // A glass pane in front of a wall hides part of it only for glass-blind sensors; an opaque board does hide it.
  const std::vector<sim::SceneObject> scene{rectangle({0, 0, 3.0}, 4, 3, sim::Material::kOpaque),
                                            rectangle({0, 0, 1.0}, 0.5, 0.5, sim::Material::kOpaque)};
  SurfaceReference reference(scene, 0.05);
  reference.observe(kIntrinsics, 160, 120, CameraPose{}, 4.0);
  OccupancyMap empty;
  const auto s = reference.score(empty);
  // The wall's visible part at 3 m spans 3.2 x 2.4 m, less the board's shadow (1.5 x 1.5 m at 3 m).
  const double visible_m2 = 3.2 * 2.4 - 1.5 * 1.5 + 0.5 * 0.5;
  EXPECT_NEAR(static_cast<double>(s.opaque_cells) * 0.05 * 0.05, visible_m2, 0.2 * visible_m2);
  EXPECT_EQ(s.opaque_covered, 0u);
}

TEST(SceneFile, RoundTripsEveryObject) {
  std::vector<sim::SceneObject> scene{rectangle({0.5, -0.25, 2.0}, 1.2, 0.8, sim::Material::kGlass)};
  scene[0].yaw_deg = 12.5;
  scene[0].name = "pane";
  sim::SceneObject box;
  box.kind = sim::SceneObject::Kind::kBox;
  box.size = Eigen::Vector3d(0.3, 0.4, 0.5);
  scene.push_back(box);
  const std::string path = (fs::path(::testing::TempDir()) / "glassfuse_scene.yaml").string();
  io::write_scene(path, scene);
  const auto back = io::read_scene(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].material, sim::Material::kGlass);
  EXPECT_EQ(back[0].name, "pane");
  EXPECT_DOUBLE_EQ(back[0].yaw_deg, 12.5);
  EXPECT_TRUE(back[0].centre.isApprox(scene[0].centre));
  EXPECT_EQ(back[1].kind, sim::SceneObject::Kind::kBox);
  EXPECT_TRUE(back[1].size.isApprox(box.size));
  std::ofstream(path) << "format: glassfuse-scene\nversion: 1\nobjects:\n  - {kind: cone, material: opaque}\n";
  try {
    io::read_scene(path);
    FAIL() << "a cone was accepted";
  } catch (const io::DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("glassfuse_scene.yaml:4: kind must be rectangle or box, not 'cone'"), std::string::npos)
        << e.what();
  }
}

// A framed pane 1.6 m ahead in a wall, an opaque wall 1.5 m behind it; the camera walks 0.4 m
// towards it, head-on (the pipeline sees the speckle).
constexpr const char* kFlight = R"(name: occupancy_pane
seed: 5
frames: 24
rate_hz: 10
trajectory:
  keyframes:
    - {t: 0.0, position: [0, 0, 0.0]}
    - {t: 2.4, position: [0, 0, 0.4]}
objects:
  - {type: rectangle, name: back, centre: [0, 0, 3.1], size: [6, 3]}
  - type: wall
    name: front
    centre: [0, 0, 1.6]
    size: [6, 3]
    openings:
      - {offset: [0.0, 0.0], size: [1.2, 1.2], frame: 0.05}
)";

TEST(OccupancyBuild, APaneMapsOnlyInTheFusedMapAndFramesWithoutAPoseAreCounted) {
  const fs::path root = fs::path(::testing::TempDir()) / "glassfuse_occupancy_build";
  fs::remove_all(root);
  fs::create_directories(root);
  std::ofstream(root / "flight.yaml") << kFlight;
  tools::simulate_to_dataset(io::load_scenario((root / "flight.yaml").string()), (root / "dataset").string());
  ASSERT_TRUE(fs::exists(root / "dataset" / "scene.yaml"));
  // Drop the poses of the last 4 frames: those frames cannot be placed.
  {
    std::ifstream in(root / "dataset" / "poses.csv");
    std::string header, line, kept;
    std::getline(in, header);
    std::vector<std::string> rows;
    while (std::getline(in, line)) rows.push_back(line);
    std::ofstream out(root / "dataset" / "poses.csv");
    out << header << "\n";
    for (size_t i = 0; i + 4 < rows.size(); ++i) out << rows[i] << "\n";
  }
  const io::Dataset dataset = io::Dataset::open((root / "dataset").string());
  const PipelineParameters params = make_preset("preset1");
  tools::process_dataset(dataset, (root / "result").string(), params);
  tools::OccupancyBuildOptions options;
  options.max_pose_age_s = 0.05;
  const auto maps = tools::build_occupancy_maps(dataset, (root / "result").string(), options);
  EXPECT_EQ(maps.frames_without_pose, 4u);
  EXPECT_EQ(maps.frames, 20u);
  ASSERT_TRUE(maps.baseline_score && maps.fused_score);
  EXPECT_GT(maps.baseline_score->glass_cells, 200u);
  EXPECT_LT(maps.baseline_score->glass_coverage(), 0.1);
  EXPECT_GT(maps.fused_score->glass_coverage(), 0.8);
  EXPECT_GT(maps.baseline_score->opaque_coverage(), 0.9);
  EXPECT_GT(maps.fused_score->opaque_coverage(), 0.9);
  // Off the pane's centre (where the speckle itself is a raw return): glass only in the fused map.
  const auto occupied = [](const OccupancyMap& m) { return m.occupied_at(0.4, 0.3, 1.575) || m.occupied_at(0.4, 0.3, 1.625); };
  EXPECT_TRUE(occupied(maps.fused));
  EXPECT_FALSE(occupied(maps.baseline));
  tools::write_occupancy_outputs(maps, root.string(), options);
  for (const char* f : {"baseline.bt", "fused.bt", "top.png", "side.png", "map_metrics.yaml"}) {
    EXPECT_TRUE(fs::exists(root / f)) << f;
  }
}

TEST(OccupancyBuild, ADatasetWithoutPosesIsRefused) {
  const fs::path root = fs::path(::testing::TempDir()) / "glassfuse_occupancy_no_poses";
  fs::remove_all(root);
  fs::create_directories(root);
  std::ofstream(root / "flight.yaml") << kFlight;
  auto scenario = io::load_scenario((root / "flight.yaml").string());
  scenario.frames = 2;
  tools::simulate_to_dataset(scenario, (root / "dataset").string());
  fs::remove(root / "dataset" / "poses.csv");
  const io::Dataset dataset = io::Dataset::open((root / "dataset").string());
  tools::process_dataset(dataset, (root / "result").string(), PipelineParameters{});
  EXPECT_THROW(tools::build_occupancy_maps(dataset, (root / "result").string(), {}), io::DatasetError);
}

TEST(OccupancyBuild, TheSuitesMappingRowsGetAMapTable) {
  const fs::path root = fs::path(::testing::TempDir()) / "glassfuse_occupancy_suite";
  fs::remove_all(root);
  fs::create_directories(root);
  std::ofstream(root / "flight.yaml") << kFlight;
  std::ofstream(root / "suite.yaml") << "rows:\n  - {id: pane, table: mapping, label: Pane, scenario: flight.yaml, preset: preset1}\n"
                                        "  - {id: pane_detection, table: detection, label: Pane, scenario: flight.yaml}\n";
  tools::SuiteOptions options;
  options.out_dir = (root / "eval").string();
  options.max_frames = 16;
  options.figures = false;
  const auto results = tools::run_suite(tools::load_suite((root / "suite.yaml").string()), options);
  ASSERT_EQ(results.size(), 2u);
  ASSERT_TRUE(results[0].occupancy.has_value());
  EXPECT_FALSE(results[1].occupancy.has_value()) << "only mapping rows are mapped";
  const auto& m = *results[0].occupancy;
  EXPECT_TRUE(m.with_map);
  EXPECT_LT(m.baseline.glass_coverage(), 0.1);
  // Without the pane map preset 1 fills the pane in 5 of these 16 frames; the other 11 see the back
  // wall through it and free its cells again (docs/mapping.md). With the map it is filled in 15.
  EXPECT_GE(m.fused.glass_coverage(), m.baseline.glass_coverage());
  EXPECT_GT(m.fused_with_map.glass_coverage(), 0.8);
  const std::string table = tools::format_map_table(results);
  EXPECT_NE(table.find("[map]"), std::string::npos) << table;
  EXPECT_NE(table.find("fused + pane map"), std::string::npos) << table;
  EXPECT_TRUE(fs::exists(root / "eval" / "maps" / "pane" / "fused.bt"));
  EXPECT_NE(tools::format_json(results).find("\"occupancy\""), std::string::npos);
}

}  // namespace
}  // namespace glassfuse
