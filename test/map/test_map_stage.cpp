// The map stage on simulated flights: a pane seen head-on (speckle) is remembered and filled in
// later frames that show no speckle of it; an object before it stays; a pane the depth contradicts
// is dropped; missing or stale poses give exactly today's result.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "glassfuse/errors.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/map/map_stage.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/sim/simulator.hpp"
#include "glassfuse/sonar_history.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/offline.hpp"
#include "map/side_view_flight.hpp"

namespace glassfuse {
namespace {

namespace fs = std::filesystem;
using namespace map_test;

double recall(const cv::Mat& mask, const cv::Mat& truth) {
  const tools::FrameScore s = tools::score_frame(mask, truth);
  return s.tp + s.fn > 0 ? static_cast<double>(s.tp) / static_cast<double>(s.tp + s.fn) : 0.0;
}

double precision(const cv::Mat& mask, const cv::Mat& truth) {
  const tools::FrameScore s = tools::score_frame(mask, truth);
  return s.tp + s.fp > 0 ? static_cast<double>(s.tp) / static_cast<double>(s.tp + s.fp) : 0.0;
}

TEST(MapStage, PaneSeenHeadOnIsStillFilledFromTheSide) {
  const sim::Simulator simulator(scenario_with("", "plain"));
  Flight with_map(make_preset("preset3"));
  PipelineParameters off = make_preset("preset3");
  off.map.enabled = false;
  Flight without_map(off);
  int speckle_frames = 0;
  for (int i = 0; i < kSideFrom; ++i) {
    speckle_frames += count_source(with_map.run(simulator, i), DetectionSource::kSpeckle) > 0 ? 1 : 0;
    without_map.run(simulator, i);
  }
  ASSERT_GE(speckle_frames, 5);
  ASSERT_EQ(with_map.map.map().confirmed_count(), 1u);
  for (int i = kSideFrom; i < 30; ++i) {
    const PipelineResult& mapped = with_map.run(simulator, i);
    const PipelineResult& plain = without_map.run(simulator, i);
    const cv::Mat truth = with_map.frame_truth.gt_mask;
    ASSERT_GT(cv::countNonZero(truth), 20000) << "frame " << i << ": the pane should be in view";
    EXPECT_EQ(count_source(plain, DetectionSource::kSpeckle), 0) << "frame " << i << ": no speckle from the side";
    EXPECT_EQ(cv::countNonZero(plain.mask), 0);
    EXPECT_EQ(count_source(mapped, DetectionSource::kMap), 1);
    EXPECT_GE(recall(mapped.mask, truth), 0.85) << "frame " << i;
    EXPECT_GE(precision(mapped.mask, truth), 0.95) << "frame " << i;
    // The fill is the pane's depth: within 2 cm of the truth at the map detection's centre.
    const GlassDetection& d = mapped.detections.back();
    const cv::Point c(cvRound(d.pixel.x), cvRound(d.pixel.y));
    if (truth.at<uint8_t>(c) != 0) {
      EXPECT_NEAR(mapped.fused.at<uint16_t>(c), with_map.frame_truth.gt_depth_mm.at<uint16_t>(c), 20);
    }
  }
  EXPECT_EQ(with_map.map.last_frame().status, MapFrameStatus::kUsed);
}

TEST(MapStage, ObjectMovedInFrontOfAMappedPaneIsNotOverwritten) {
  const sim::Simulator mapping(scenario_with("", "plain"));
  // A post between the side position and the pane, covering about a quarter of the pane's view.
  const sim::Simulator blocked(scenario_with(
      "  - {type: box, name: post, centre: [-0.45, 0.0, 1.25], size: [0.12, 1.6, 0.12]}\n", "post"));
  Flight flight(make_preset("preset3"));
  for (int i = 0; i < kSideFrom; ++i) flight.run(mapping, i);
  ASSERT_EQ(flight.map.map().confirmed_count(), 1u);
  for (int i = kSideFrom; i < 30; ++i) {
    const PipelineResult& r = flight.run(blocked, i);
    const cv::Mat& truth = flight.frame_truth.gt_mask;
    // The post's pixels: a near return (< 1.5 m) where the pane lies farther behind.
    const cv::Mat& depth = flight.frame_truth.depth_mm;
    const cv::Mat post = (depth > 0) & (depth < 1500);
    ASSERT_GT(cv::countNonZero(post), 2000) << "frame " << i;
    EXPECT_EQ(cv::countNonZero(r.mask & post), 0) << "frame " << i << ": the post was painted over";
    EXPECT_GE(recall(r.mask, truth), 0.8) << "frame " << i;
  }
  EXPECT_EQ(flight.map.map().confirmed_count(), 1u);  // a partial occlusion does not drop the pane
}

TEST(MapStage, PaneContradictedByReturnsIsDropped) {
  const sim::Simulator mapping(scenario_with("", "plain"));
  // A board right in front of the whole pane: valid returns well before it across its projection.
  const sim::Simulator boarded(scenario_with(
      "  - {type: box, name: board, centre: [-0.3, 0.0, 1.4], size: [1.6, 1.6, 0.05]}\n", "board"));
  PipelineParameters params = make_preset("preset3");
  Flight flight(params);
  for (int i = 0; i < kSideFrom; ++i) flight.run(mapping, i);
  ASSERT_EQ(flight.map.map().confirmed_count(), 1u);
  int i = kSideFrom;
  for (; i < kSideFrom + params.map.drop_count - 1; ++i) {
    flight.run(boarded, i);
    EXPECT_EQ(flight.map.map().confirmed_count(), 1u) << "frame " << i << ": dropped too early";
  }
  flight.run(boarded, i++);
  EXPECT_EQ(flight.map.map().confirmed_count(), 0u);
  EXPECT_EQ(flight.map.map().counters().dropped_contradicted, 1u);
  // With the board gone again the pane is not drawn: it is no longer in the map.
  const PipelineResult& after = flight.run(mapping, i);
  EXPECT_EQ(count_source(after, DetectionSource::kMap), 0);
  EXPECT_EQ(cv::countNonZero(after.mask), 0);
}

TEST(MapStage, MissingOrStalePosesGiveTodaysResult) {
  sim::Scenario scenario = scenario_with("", "plain");
  const fs::path dir = fs::path(::testing::TempDir()) / "glassfuse_map_poses";
  fs::remove_all(dir);
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
  ASSERT_TRUE(fs::exists(dir / "dataset" / "poses.csv"));
  const PipelineParameters params = make_preset("preset3");
  PipelineParameters off = params;
  off.map.enabled = false;

  const io::Dataset with_poses = io::Dataset::open((dir / "dataset").string());
  ASSERT_EQ(with_poses.poses().size(), 30u);
  tools::process_dataset(with_poses, (dir / "off").string(), off);
  const tools::ProcessSummary mapped = tools::process_dataset(with_poses, (dir / "mapped").string(), params);
  EXPECT_EQ(mapped.frames_with_pose, 30u);
  EXPECT_GE(mapped.frames_map_filled, 10u);
  EXPECT_GE(tools::differing_masks((dir / "mapped").string(), (dir / "off").string()), 10);

  // Stale: the odometry stops after its second pose; from 0.3 s on the newest pose is older than
  // map.max_pose_age_s (0.1 s), so those frames run without the map. Only the frames with a
  // usable pose may differ from the run without the map (the pane confirmed by then fills the
  // rest of its frame's opening, docs/map.md).
  const std::string poses_csv = (dir / "dataset" / "poses.csv").string();
  std::ifstream in(poses_csv);
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  in.close();
  std::ofstream(poses_csv) << header << "\n" << first << "\n" << second << "\n";
  const tools::ProcessSummary stale =
      tools::process_dataset(io::Dataset::open((dir / "dataset").string()), (dir / "stale").string(), params);
  EXPECT_EQ(stale.frames_with_pose, 3u);  // frames 0 and 1, and frame 2 holding frame 1's pose 0.1 s on
  // Missing: no poses.csv at all.
  fs::remove(poses_csv);
  const tools::ProcessSummary missing =
      tools::process_dataset(io::Dataset::open((dir / "dataset").string()), (dir / "missing").string(), params);
  EXPECT_EQ(missing.frames_with_pose, 0u);
  EXPECT_EQ(tools::differing_masks((dir / "missing").string(), (dir / "off").string()), 0);
  EXPECT_LE(tools::differing_masks((dir / "stale").string(), (dir / "off").string()),
            static_cast<int>(stale.frames_with_pose));
}

TEST(MapStage, DisabledCostsNothingAndReturnsThePipelinesResult) {
  const sim::Simulator simulator(scenario_with("", "plain"));
  PipelineParameters params = make_preset("preset3");
  params.map.enabled = false;
  Flight flight(params);
  for (int i = 0; i < 12; ++i) {
    const PipelineResult& r = flight.run(simulator, i);
    EXPECT_EQ(&r, flight.speckle) << "frame " << i << ": a disabled map must hand the pipeline's result through";
  }
  EXPECT_TRUE(flight.map.map().panes().empty());
  EXPECT_EQ(flight.map.last_frame().status, MapFrameStatus::kDisabled);
}

TEST(MapStage, ResetClearsTheMapAndBadInputIsRefused) {
  const sim::Simulator simulator(scenario_with("", "plain"));
  PipelineParameters params = make_preset("preset3");
  Flight flight(params);
  for (int i = 0; i < 12; ++i) flight.run(simulator, i);
  ASSERT_FALSE(flight.map.map().panes().empty());
  params.map.reset = true;
  flight.map.set_parameters(params.map);
  EXPECT_TRUE(flight.map.map().panes().empty());
  const PipelineResult& r = flight.pipeline.process(
      DepthFrameView{flight.frame_truth.depth_mm, cv::Mat(), simulator.intrinsics(), flight.frame_truth.stamp_ns + 1}, std::nullopt);
  EXPECT_THROW(flight.map.apply(r, cv::Mat(10, 10, CV_32FC1), simulator.intrinsics(), 0, CameraPose{}), InputError);
}

}  // namespace
}  // namespace glassfuse
