// The map stage takes back a speckle detection of a diffuse thing (docs/map.md, "Specular or
// diffuse"): once the parallax test refuted the pane a thing made, the pipeline's own fill of that
// thing's later sightings leaves the mask and the fused depth gets the raw returns back.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/synthetic.hpp"
#include "glassfuse/map/map_stage.hpp"

namespace glassfuse {
namespace {

constexpr int kRetractWidth = 640, kRetractHeight = 480;
constexpr int kRetractHalfBox = 10;             // the fill: a 21 x 21 px box about the thing
constexpr float kBackgroundM = 4.2f;            // what the raw frame holds there (the filter removed it)
constexpr uint16_t kFilledMm = 3000;            // the pipeline's fill

struct RetractFrame {
  PipelineResult result;
  cv::Mat filtered, unfiltered;
  CameraPose pose;
  cv::Rect box;
};

// The thing at world `item` seen from `viewpoint` (camera axes = world axes): the pipeline's
// speckle detection there, its plane normal to the ray as pane_from_speckle makes it.
RetractFrame retract_frame(const Eigen::Vector3d& viewpoint, const Eigen::Vector3d& item, int frame) {
  const CameraIntrinsics k = test::vga_intrinsics();
  const Eigen::Vector3d in_camera = item - viewpoint;
  const int u = static_cast<int>(std::lround(k.cx + k.fx * in_camera.x() / in_camera.z()));
  const int v = static_cast<int>(std::lround(k.cy + k.fy * in_camera.y() / in_camera.z()));
  RetractFrame f;
  f.box = cv::Rect(u - kRetractHalfBox, v - kRetractHalfBox, 2 * kRetractHalfBox + 1, 2 * kRetractHalfBox + 1);
  f.result.mask = cv::Mat::zeros(kRetractHeight, kRetractWidth, CV_8UC1);
  f.result.fused = cv::Mat::zeros(kRetractHeight, kRetractWidth, CV_16UC1);
  f.result.mask(f.box).setTo(255);
  f.result.fused(f.box).setTo(kFilledMm);
  GlassDetection d;
  d.plane.normal = in_camera.normalized();
  d.plane.offset = d.plane.normal.dot(in_camera);
  d.region = f.box;
  d.filled_pixels = static_cast<uint32_t>(f.box.area());
  f.result.detections.push_back(d);
  f.filtered = cv::Mat::zeros(kRetractHeight, kRetractWidth, CV_32FC1);
  f.unfiltered = cv::Mat::zeros(kRetractHeight, kRetractWidth, CV_32FC1);
  f.unfiltered(f.box).setTo(kBackgroundM);
  f.pose.stamp_ns = frame * 100'000'000LL;
  f.pose.position = viewpoint;
  return f;
}

// The shelving row's approach (7 cm a frame along z) past an item 0.5 m to its side, 3 m ahead.
Eigen::Vector3d retract_viewpoint(int frame) { return {0, 0, 0.07 * frame}; }
const Eigen::Vector3d kRetractItem(0.5, 0, 3);

TEST(MapRetraction, AThingsSightingsAfterItsRefutationLeaveTheMaskWithTheirRawDepth) {
  MapStage stage;
  const CameraIntrinsics k = test::vga_intrinsics();
  int first_retracted = -1;
  for (int frame = 0; frame < 20; ++frame) {
    RetractFrame f = retract_frame(retract_viewpoint(frame), kRetractItem, frame);
    const PipelineResult& out = stage.apply(f.result, f.filtered, k, f.pose.stamp_ns, f.pose, f.unfiltered);
    const MapFrameStats& stats = stage.last_frame();
    if (stats.detections_retracted == 0) {
      ASSERT_LT(first_retracted, 0) << "frame " << frame << ": once refuted, every sighting is taken back";
      EXPECT_GE(cv::countNonZero(out.mask(f.box)), f.box.area()) << "frame " << frame;
      continue;
    }
    if (first_retracted < 0) first_retracted = frame;
    EXPECT_EQ(stats.detections_retracted, 1) << "frame " << frame;
    EXPECT_EQ(stats.retracted_pixels, static_cast<uint32_t>(f.box.area())) << "frame " << frame;
    EXPECT_TRUE(out.detections.empty()) << "frame " << frame;
    EXPECT_EQ(cv::countNonZero(out.mask), 0) << "frame " << frame << ": nor is the refuted pane drawn";
    cv::Mat expected(f.box.size(), CV_16UC1, cv::Scalar(4200));
    EXPECT_EQ(cv::countNonZero(out.fused(f.box) != expected), 0) << "frame " << frame;
    // The pipeline's own result (the copying path) is untouched.
    EXPECT_EQ(cv::countNonZero(f.result.mask), f.box.area());
  }
  // The parallax test refutes the thing at frames 8-10 (test_pane_parallax.cpp); from there on.
  EXPECT_GE(first_retracted, 8);
  EXPECT_LE(first_retracted, 11);
}

TEST(MapRetraction, ASightingIsJudgedByTheWholeFramesVotesAndOneDiffuseVoteSuspends) {
  // Each frame holds two detections of the thing (two kernels' boxes on it). In the frame of its
  // first votes, the first sighting votes before the second: it is taken back too, as is a
  // sighting of a pane with one diffuse vote and none specular (not drawn by the map either).
  MapStage stage;
  const CameraIntrinsics k = test::vga_intrinsics();
  int first_voted = -1;
  for (int frame = 0; frame < 20; ++frame) {
    RetractFrame f = retract_frame(retract_viewpoint(frame), kRetractItem, frame);
    GlassDetection again = f.result.detections.front();
    again.region = cv::Rect(f.box.x + 2, f.box.y + 2, f.box.width - 4, f.box.height - 4);
    f.result.detections.push_back(again);
    stage.apply(f.result, f.filtered, k, f.pose.stamp_ns, f.pose, f.unfiltered);
    const PaneMap& map = stage.map();
    const int diffuse = map.panes().empty() ? 0 : map.panes().front().diffuse_votes;
    if (diffuse == 0) {
      EXPECT_EQ(stage.last_frame().detections_retracted, 0) << "frame " << frame;
      continue;
    }
    if (first_voted < 0) first_voted = frame;
    EXPECT_EQ(stage.last_frame().detections_retracted, 2) << "frame " << frame;
    EXPECT_EQ(stage.last_frame().retracted_pixels, static_cast<uint32_t>(f.box.area())) << "frame " << frame;
  }
  EXPECT_GE(first_voted, 8);
  EXPECT_LE(first_voted, 11);
}

TEST(MapRetraction, ADiffuseMajorityBeforeTheRefutationIsTakenBack) {
  // One sighting a frame: the frame of the first diffuse vote (1 against 0) already takes it back.
  MapStage stage;
  const CameraIntrinsics k = test::vga_intrinsics();
  bool saw_suspended = false;
  for (int frame = 0; frame < 20; ++frame) {
    RetractFrame f = retract_frame(retract_viewpoint(frame), kRetractItem, frame);
    stage.apply(f.result, f.filtered, k, f.pose.stamp_ns, f.pose, f.unfiltered);
    const MapPane& pane = stage.map().panes().front();
    if (pane.refuted || pane.diffuse_votes == 0) continue;
    saw_suspended = true;
    EXPECT_EQ(stage.last_frame().detections_retracted, 1) << "frame " << frame << ": diffuse 1, specular 0";
  }
  EXPECT_TRUE(saw_suspended);
}

TEST(MapRetraction, InPlaceAndWithoutTheRawFrameTheFilteredReturnsAreRestored) {
  MapStage stage;
  const CameraIntrinsics k = test::vga_intrinsics();
  int retracted = 0;
  for (int frame = 0; frame < 20; ++frame) {
    RetractFrame f = retract_frame(retract_viewpoint(frame), kRetractItem, frame);
    f.filtered(f.box).setTo(0.5f);  // something the filter kept
    stage.apply_in_place(f.result, f.filtered, k, f.pose.stamp_ns, f.pose);
    if (stage.last_frame().detections_retracted == 0) continue;
    ++retracted;
    EXPECT_EQ(cv::countNonZero(f.result.mask), 0) << "frame " << frame;
    cv::Mat expected(f.box.size(), CV_16UC1, cv::Scalar(500));
    EXPECT_EQ(cv::countNonZero(f.result.fused(f.box) != expected), 0) << "frame " << frame;
  }
  EXPECT_GE(retracted, 9);
}

TEST(MapRetraction, WithTheParallaxTestOffNothingIsTakenBack) {
  MapParams off;
  off.parallax_min_deg = 0;
  MapStage stage(off);
  const CameraIntrinsics k = test::vga_intrinsics();
  for (int frame = 0; frame < 20; ++frame) {
    RetractFrame f = retract_frame(retract_viewpoint(frame), kRetractItem, frame);
    const PipelineResult& out = stage.apply(f.result, f.filtered, k, f.pose.stamp_ns, f.pose, f.unfiltered);
    EXPECT_EQ(stage.last_frame().detections_retracted, 0) << "frame " << frame;
    EXPECT_EQ(out.detections.empty(), false) << "frame " << frame;
    EXPECT_GE(cv::countNonZero(out.mask(f.box)), f.box.area()) << "frame " << frame;
  }
}

}  // namespace
}  // namespace glassfuse
