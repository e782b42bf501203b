// Openings in a known pane's wall (wall_openings.hpp, docs/map.md "Openings in a known wall"):
// the finder on drawn depth images (a hole, a doorway, the open space around a frame, a wall seen
// too obliquely), then the map stage on a simulated flight: a second pane in the wall of a
// confirmed one is filled before any speckle shows on it, and a doorway beside it is not.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/synthetic.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/map/wall_openings.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "map/side_view_flight.hpp"

namespace glassfuse {
namespace wall_openings_test {  // named: the test files are built as one unit

constexpr int kWidth = 640, kHeight = 480;
constexpr int kCell = WallOpeningFinder::kCellPx;

// The depth of the plane normal . X = offset along each pixel's optical axis; 0 where it lies behind.
cv::Mat plane_depth(const Eigen::Vector3d& normal, double offset) {
  const CameraIntrinsics k = test::vga_intrinsics();
  cv::Mat depth(kHeight, kWidth, CV_32FC1);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const double along = normal.dot(Eigen::Vector3d((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0));
      const double z = std::abs(along) > 1e-9 ? offset / along : -1.0;
      depth.at<float>(y, x) = z > 0 ? static_cast<float>(z) : 0.f;
    }
  }
  return depth;
}

// The finder on a metric image (no glass in it), sampled at each cell's centre as the map stage
// samples the frame.
size_t find(WallOpeningFinder& finder, const cv::Mat& depth, const Eigen::Vector3d& normal, double offset,
            const WallOpeningParams& params = {}, const SonarEcho& sonar = {}, const std::vector<PaneBand>& panes = {}) {
  cv::Mat samples(depth.rows / kCell, depth.cols / kCell, CV_32FC1);
  for (int gy = 0; gy < samples.rows; ++gy) {
    for (int gx = 0; gx < samples.cols; ++gx) {
      samples.at<float>(gy, gx) = depth.at<float>(gy * kCell + kCell / 2, gx * kCell + kCell / 2);
    }
  }
  return finder.find(samples, normal, offset, test::vga_intrinsics(), params, sonar, panes);
}

// The cells an opening covers, as a pixel box (its runs' outer cells).
cv::Rect pixel_box(const WallOpening& opening) {
  int x0 = 1 << 30, x1 = -1;
  for (const auto& run : opening.runs) {
    x0 = std::min(x0, run.first);
    x1 = std::max(x1, run.last);
  }
  const int y0 = opening.runs.front().row, y1 = opening.runs.back().row;
  return {x0 * kCell, y0 * kCell, (x1 - x0 + 1) * kCell, (y1 - y0 + 1) * kCell};
}

const Eigen::Vector3d kFacing = Eigen::Vector3d::UnitZ();  // a wall square to the camera

TEST(WallOpenings, AHoleInTheWallIsFoundWithItsExtent) {
  cv::Mat depth = plane_depth(kFacing, 2.0);
  const cv::Rect hole(200, 120, 160, 200);
  depth(hole).setTo(0.f);                                   // no return: glass with nothing behind
  depth(cv::Rect(260, 200, 40, 40)).setTo(3.5f);            // and something seen through it
  WallOpeningFinder finder;
  ASSERT_EQ(find(finder, depth, kFacing, 2.0), 1u);
  const WallOpening& opening = finder.opening(0);
  const cv::Rect box = pixel_box(opening);
  EXPECT_LE(std::abs(box.x - hole.x), kCell);
  EXPECT_LE(std::abs(box.y - hole.y), kCell);
  EXPECT_LE(std::abs(box.br().x - hole.br().x), kCell);
  EXPECT_LE(std::abs(box.br().y - hole.br().y), kCell);
  EXPECT_EQ(opening.area_cells, (hole.width / kCell) * (hole.height / kCell));
  EXPECT_EQ(opening.rim_other, 0);
  EXPECT_EQ(opening.rim_wall, 2 * (hole.width + hole.height) / kCell);
}

TEST(WallOpenings, ADoorwayWhoseFloorRunsBeforeTheWallIsNoOpening) {
  cv::Mat depth = plane_depth(kFacing, 2.0);
  depth(cv::Rect(200, 120, 160, 280)).setTo(0.f);
  depth(cv::Rect(0, 400, kWidth, 80)).setTo(1.6f);  // the floor before the wall, under the doorway too
  WallOpeningFinder finder;
  EXPECT_EQ(find(finder, depth, kFacing, 2.0), 0u);
  // The same hole with a sill under it is a window.
  depth(cv::Rect(200, 380, 160, 20)).setTo(2.0f);
  EXPECT_EQ(find(finder, depth, kFacing, 2.0), 1u);
}

// The height along the camera's up of pixel row v on a wall square to the camera at `depth`.
double up_at(double v, double depth) {
  const CameraIntrinsics k = test::vga_intrinsics();
  return -(v - k.cy) / k.fy * depth;
}

TEST(WallOpenings, AWindowWhoseLintelIsOutOfViewIsOneWhenAPaneOfTheWallSharesItsSill) {
  // Close to a tall window the lintel lies above the image (row 0 is 0.6 m up at 1.5 m); its sill
  // is at row 380. A confirmed pane of the wall with its sill there that reaches above the view
  // says the opening is a window of the same row.
  cv::Mat depth = plane_depth(kFacing, 1.5);
  depth(cv::Rect(200, 0, 200, 380)).setTo(0.f);
  const double sill = up_at(380, 1.5), view_top = up_at(0, 1.5);
  WallOpeningFinder finder;
  const std::vector<PaneBand> neighbour{{sill, view_top + 0.5}};
  ASSERT_EQ(find(finder, depth, kFacing, 1.5, {}, {}, neighbour), 1u);
  EXPECT_EQ(pixel_box(finder.opening(0)).y, 0);
  // Not without such a pane: the open space above a parapet or a half partition has a sill too.
  EXPECT_EQ(find(finder, depth, kFacing, 1.5), 0u);
  const std::vector<PaneBand> lower_sill{{sill - 0.3, view_top + 0.5}}, below_view{{sill, view_top - 0.2}};
  EXPECT_EQ(find(finder, depth, kFacing, 1.5, {}, {}, lower_sill), 0u) << "a parapet beside a taller window";
  EXPECT_EQ(find(finder, depth, kFacing, 1.5, {}, {}, below_view), 0u) << "the pane ends below the view's top";
  // A parapet the width of the view with nothing above it, beside a window whose sill is lower.
  cv::Mat parapet = plane_depth(kFacing, 1.5);
  parapet(cv::Rect(0, 0, kWidth, 300)).setTo(0.f);
  EXPECT_EQ(find(finder, parapet, kFacing, 1.5, {}, {}, lower_sill), 0u);

  // A lintel over an opening that runs out of the image's bottom: a doorway as often as a window.
  cv::Mat door = plane_depth(kFacing, 1.5);
  door(cv::Rect(200, 100, 200, 380)).setTo(0.f);
  EXPECT_EQ(find(finder, door, kFacing, 1.5, {}, {}, neighbour), 0u);
  // Nor one cut by both edges: nothing in the plane closes it.
  cv::Mat strip = plane_depth(kFacing, 1.5);
  strip(cv::Rect(200, 0, 200, kHeight)).setTo(0.f);
  EXPECT_EQ(find(finder, strip, kFacing, 1.5, {}, {}, neighbour), 0u);
  // Nor the open space above a free-standing frame nearly as wide as the view, on a floor that
  // runs before it, even beside a pane whose sill is at the frame's top: the top bar is no sill,
  // another opening (the frame's inside) lies under it. The inside is one.
  cv::Mat frame = cv::Mat::zeros(kHeight, kWidth, CV_32FC1);
  const cv::Rect outer(24, 100, 592, 300), inner(48, 124, 544, 252);
  plane_depth(kFacing, 1.5)(outer).copyTo(frame(outer));
  frame(inner).setTo(0.f);
  frame(cv::Rect(0, 400, kWidth, 80)).setTo(1.2f);
  const std::vector<PaneBand> at_top_bar{{up_at(100, 1.5), view_top + 0.5}};
  ASSERT_EQ(find(finder, frame, kFacing, 1.5, {}, {}, at_top_bar), 1u);
  EXPECT_LE(std::abs(pixel_box(finder.opening(0)).y - inner.y), kCell);
}

TEST(WallOpenings, AWindowTheSonarHearsThroughIsAHoleNotGlass) {
  // A window around the optical axis, its sonar beam (10 deg: ~106 px about the centre) inside it.
  cv::Mat depth = plane_depth(kFacing, 2.0);
  depth(cv::Rect(150, 60, 340, 360)).setTo(0.f);
  WallOpeningFinder finder;
  EXPECT_EQ(find(finder, depth, kFacing, 2.0), 1u) << "no sonar reading: the ToF's verdict";
  EXPECT_EQ(find(finder, depth, kFacing, 2.0, {}, {true, 2.02}), 1u) << "an echo at the plane: glass";
  EXPECT_EQ(finder.heard_through(), 0);
  EXPECT_EQ(find(finder, depth, kFacing, 2.0, {}, {true, 3.4}), 0u) << "an echo from beyond: an open window";
  EXPECT_EQ(finder.heard_through(), 1);
  WallOpeningParams deaf;
  deaf.sonar_half_angle_deg = 0;
  EXPECT_EQ(find(finder, depth, kFacing, 2.0, deaf, {true, 3.4}), 1u);

  // The beam partly on the wall: what it hears may be the wall; the ToF's verdict stands.
  cv::Mat aside = plane_depth(kFacing, 2.0);
  aside(cv::Rect(300, 60, 300, 360)).setTo(0.f);
  EXPECT_EQ(find(finder, aside, kFacing, 2.0, {}, {true, 3.4}), 1u);
  EXPECT_EQ(finder.heard_through(), 0);
  // A wall 20 deg off the sonar's axis echoes away from it: no verdict either.
  const Eigen::Vector3d yawed = Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitY()) * kFacing;
  cv::Mat turned = plane_depth(yawed, 2.0);
  turned(cv::Rect(150, 60, 340, 360)).setTo(0.f);
  EXPECT_EQ(find(finder, turned, yawed, 2.0, {}, {true, 3.4}), 1u);
}

TEST(WallOpenings, TheOpenSpaceAroundAFreeStandingFrameIsNoOpening) {
  // Only a frame at the plane, nothing else in range: its inside is an opening, its outside the
  // open space around it (it meets all four image borders).
  cv::Mat depth = cv::Mat::zeros(kHeight, kWidth, CV_32FC1);
  const cv::Mat plane = plane_depth(kFacing, 2.0);
  const cv::Rect outer(150, 100, 300, 260), inner(170, 120, 260, 220);
  plane(outer).copyTo(depth(outer));
  depth(inner).setTo(0.f);
  WallOpeningFinder finder;
  ASSERT_EQ(find(finder, depth, kFacing, 2.0), 1u);
  const cv::Rect box = pixel_box(finder.opening(0));
  EXPECT_LE(std::abs(box.x - inner.x), kCell);
  EXPECT_LE(std::abs(box.br().y - inner.br().y), kCell);
}

TEST(WallOpenings, SomethingBeforeMuchOfTheRimOrAWallSeenTooObliquelyIsNoOpening) {
  cv::Mat depth = plane_depth(kFacing, 2.0);
  depth(cv::Rect(200, 120, 160, 200)).setTo(0.f);
  depth(cv::Rect(150, 80, 60, 280)).setTo(1.0f);   // a post before the hole's left side...
  depth(cv::Rect(350, 80, 60, 280)).setTo(1.0f);   // ...and its right side: half the rim is not the wall
  WallOpeningFinder finder;
  EXPECT_EQ(find(finder, depth, kFacing, 2.0), 0u);
  WallOpeningParams lenient;
  lenient.rim_fraction = 0.3;
  EXPECT_EQ(find(finder, depth, kFacing, 2.0, lenient), 1u);

  // A wall yawed 75 deg from the camera's axis: its returns would fade; it is not searched.
  const Eigen::Vector3d oblique = Eigen::AngleAxisd(75 * M_PI / 180, Eigen::Vector3d::UnitY()) * kFacing;
  cv::Mat steep = plane_depth(oblique, 0.5);
  steep(cv::Rect(280, 140, 80, 200)).setTo(0.f);
  EXPECT_EQ(find(finder, steep, oblique, 0.5), 0u);
  WallOpeningParams wide;
  wide.max_incidence_deg = 89;
  wide.max_depth_m = 20;
  EXPECT_EQ(find(finder, steep, oblique, 0.5, wide), 1u);
}

// A wall at z = 2 m with the known pane (speckles head-on, frames 0-11) and, 0.4 m of wall to its
// right, a second opening; then the camera turns 32 deg to the right towards the second opening
// (frames 20-29): far off its perpendicular, so no speckle can show on it.
std::string two_openings_yaml(const std::string& second) {
  return R"(name: map_wall_openings
seed: 5
frames: 30
rate_hz: 10
trajectory:
  keyframes:
    - {t: 0.0, position: [0, 0, 0.0]}
    - {t: 1.2, position: [0, 0, 0.2]}
    - {t: 2.0, position: [0, 0, 0.2], yaw_deg: 32}
    - {t: 3.0, position: [0, 0, 0.2], yaw_deg: 32}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.0, 1.0], size: [8, 4], pitch_deg: 90}
  - type: wall
    name: wall
    centre: [0, -0.3, 2.0]
    size: [6, 2.6]
    openings:
      - {offset: [0.0, 0.3], size: [1.2, 1.3]}
      - )" + second + "\n";
}

sim::Scenario scenario(const std::string& second, const std::string& name) {
  return map_test::scenario_from_yaml(two_openings_yaml(second), "openings_" + name);
}

// The second opening: x 1.0-2.0 m on the wall's plane z = 2 m, rows y0-y1 (y down).
std::vector<Eigen::Vector3d> second_opening(double y0, double y1) {
  return {{1.0, y0, 2.0}, {2.0, y0, 2.0}, {2.0, y1, 2.0}, {1.0, y1, 2.0}};
}

// The pixels the world quad covers, seen from `pose` (all corners before the camera).
cv::Mat quad_pixels(const std::vector<Eigen::Vector3d>& corners, const CameraPose& pose) {
  const CameraIntrinsics k = test::vga_intrinsics();
  const Eigen::Matrix3d to_camera = pose.orientation.toRotationMatrix().transpose();
  std::vector<cv::Point> polygon;
  for (const auto& corner : corners) {
    const Eigen::Vector3d c = to_camera * (corner - pose.position);
    polygon.emplace_back(cvRound(k.fx * c.x() / c.z() + k.cx), cvRound(k.fy * c.y() / c.z() + k.cy));
  }
  cv::Mat mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  cv::fillConvexPoly(mask, polygon, 255);
  return mask;
}

struct Scores {
  double recall = 0, precision = 1;  // recall within the second opening; precision of the whole mask
  int frames_in_view = 0;            // frames where the second opening covers 20000 px or more
  int masked_in_opening = 0;         // mask pixels within the second opening, all frames
};

// The side-view frames of a flight that confirmed the first pane head-on.
Scores side_view(const sim::Simulator& simulator, const PipelineParameters& params,
                 const std::vector<Eigen::Vector3d>& opening) {
  map_test::Flight flight(params);
  for (int i = 0; i < map_test::kSideFrom; ++i) flight.run(simulator, i);
  EXPECT_GE(flight.map.map().confirmed_count(), 1u) << "the first pane should be confirmed head-on";
  const std::vector<CameraPose> poses = simulator.odometry();
  int64_t tp = 0, fn = 0, masked = 0, correct = 0;
  Scores s;
  for (int i = map_test::kSideFrom; i < 30; ++i) {
    const PipelineResult& r = flight.run(simulator, i);
    EXPECT_EQ(map_test::count_source(*flight.speckle, DetectionSource::kSpeckle), 0) << "frame " << i;
    const cv::Mat inside = quad_pixels(opening, poses[static_cast<size_t>(i)]);
    const cv::Mat& truth = flight.frame_truth.gt_mask;
    s.frames_in_view += cv::countNonZero(inside) >= 20000 ? 1 : 0;
    s.masked_in_opening += cv::countNonZero(r.mask & inside);
    tp += cv::countNonZero(r.mask & truth & inside);
    fn += cv::countNonZero(~r.mask & truth & inside);
    masked += cv::countNonZero(r.mask);
    correct += cv::countNonZero(r.mask & truth);
  }
  if (tp + fn > 0) s.recall = static_cast<double>(tp) / static_cast<double>(tp + fn);
  if (masked > 0) s.precision = static_cast<double>(correct) / static_cast<double>(masked);
  return s;
}

TEST(MapOpenings, ASecondPaneInTheWallOfAConfirmedOneIsFilledBeforeItsFirstSpeckle) {
  const sim::Simulator simulator(scenario("{offset: [1.5, 0.3], size: [1.0, 1.3]}", "second_pane"));
  const PipelineParameters params = make_preset("preset3");
  const auto opening = second_opening(-0.65, 0.65);
  const Scores with = side_view(simulator, params, opening);
  ASSERT_EQ(with.frames_in_view, 10) << "the second pane should be in the side view";
  EXPECT_GE(with.recall, 0.85);
  EXPECT_GE(with.precision, 0.95);
  PipelineParameters off = params;
  off.map.fill_openings = false;
  const Scores without = side_view(simulator, off, opening);
  EXPECT_EQ(without.masked_in_opening, 0) << "without openings only the first pane's polygon is drawn";
}

TEST(MapOpenings, ADoorwayBesideAConfirmedPaneIsNotFilled) {
  // The second opening reaches the floor and holds no glass: the floor runs through it.
  const sim::Simulator simulator(
      scenario("{offset: [1.5, 0.0], size: [1.0, 2.6], glass: false, frame: 0.0}", "doorway"));
  const auto doorway = second_opening(-1.6, 1.0);
  const Scores s = side_view(simulator, make_preset("preset3"), doorway);
  ASSERT_EQ(s.frames_in_view, 10);
  EXPECT_EQ(s.masked_in_opening, 0) << "the doorway was filled as glass";
}

TEST(MapOpenings, TheNodesInPlacePathFillsTheSamePixelsAsTheCopy) {
  // The node draws into the pipeline's own result (apply_in_place); process copies (apply).
  const sim::Simulator simulator(scenario("{offset: [1.5, 0.3], size: [1.0, 1.3]}", "in_place"));
  const PipelineParameters params = make_preset("preset3");
  map_test::Flight copying(params), in_place(params);
  const std::vector<CameraPose> poses = simulator.odometry();
  int openings = 0;
  for (int i = 0; i < 30; ++i) {
    const PipelineResult& copied = copying.run(simulator, i);
    in_place.process(simulator, i);
    PipelineResult& own = in_place.pipeline.last_result();
    in_place.map.apply_in_place(own, in_place.pipeline.filtered_metres(), in_place.view.intrinsics,
                                in_place.view.stamp_ns, poses[static_cast<size_t>(i)]);
    openings += in_place.map.last_frame().openings;
    EXPECT_EQ(cv::countNonZero(own.mask != copied.mask), 0) << "frame " << i;
    EXPECT_EQ(cv::countNonZero(own.fused != copied.fused), 0) << "frame " << i;
    ASSERT_EQ(own.detections.size(), copied.detections.size()) << "frame " << i;
    for (size_t d = 0; d < own.detections.size(); ++d) {
      const GlassDetection &a = own.detections[d], &b = copied.detections[d];
      EXPECT_EQ(a.source, b.source) << "frame " << i;
      EXPECT_EQ(a.region, b.region) << "frame " << i;
      EXPECT_EQ(a.track_id, b.track_id) << "frame " << i;
      EXPECT_EQ(a.filled_pixels, b.filled_pixels) << "frame " << i;
      EXPECT_EQ(a.depth_m, b.depth_m) << "frame " << i;
    }
  }
  EXPECT_GE(openings, 10) << "the flight should have openings to compare";
}

// A prior pane at `z` (normal +z) over x0..x1, y0..y1 in the world = camera frame here.
PriorPane prior_pane(uint32_t id, double x0, double x1, double y0, double y1, double z) {
  PriorPane p;
  p.id = id;
  p.normal = Eigen::Vector3d::UnitZ();
  p.offset = z;
  p.outline = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  p.observations = 5;
  return p;
}

TEST(MapOpenings, AGlassPaneBeforeAWindowedWallIsNoHoleInThatWallAndPanesAreNotSelfObserved) {
  // A window (pane 1) in a back wall at 3 m, and a glass pane (2) at 2 m before that wall: the ToF
  // sees the wall through pane 2 at the wall's depth. Pane 2's drawn pixels are glass before the
  // wall, not an opening of it; and neither pane's own, already covered opening is observed again.
  const CameraIntrinsics k = test::vga_intrinsics();
  MapStage stage;
  stage.load_prior({prior_pane(1, -1.5, -1.1, -0.3, 0.3, 3.0), prior_pane(2, 0.2, 0.6, -0.2, 0.2, 2.0)});
  cv::Mat returns(kHeight, kWidth, CV_32FC1);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const double rx = (x - k.cx) / k.fx, ry = (y - k.cy) / k.fy;
      const bool window = rx * 3 > -1.5 && rx * 3 < -1.1 && std::abs(ry * 3) < 0.3;
      returns.at<float>(y, x) = window ? 0.f : 3.0f;
    }
  }
  for (int frame = 0; frame < 6; ++frame) {
    PipelineResult r;
    r.fused = returns.clone();
    r.mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
    CameraPose pose;
    pose.stamp_ns = frame * 100'000'000LL;
    stage.apply_in_place(r, returns, k, pose.stamp_ns, pose);
    EXPECT_EQ(map_test::count_source(r, DetectionSource::kMap), 2) << "frame " << frame;
  }
  ASSERT_EQ(stage.map().panes().size(), 2u) << "a pane was made on the solid wall behind pane 2";
  for (const MapPane& pane : stage.map().panes()) EXPECT_EQ(pane.observations, 5u) << "pane " << pane.id;
  EXPECT_EQ(stage.map().counters().opening_observations, 0u);
}

TEST(MapOpenings, AnOpeningTheSonarHearsThroughIsNotFilledAndIsCounted) {
  // A known pane (1) at the left of a wall 2 m ahead, and a window around the optical axis that
  // holds the sonar's whole beam. The frame's echo decides: from beyond the wall, a hole; at it,
  // glass; none, the ToF's verdict (glass).
  const CameraIntrinsics k = test::vga_intrinsics();
  cv::Mat returns(kHeight, kWidth, CV_32FC1, cv::Scalar(2.0f));
  returns(cv::Rect(150, 60, 340, 360)).setTo(0.f);
  returns(cv::Rect(10, 140, 80, 200)).setTo(0.f);  // pane 1's own opening
  struct Case {
    SonarStatus sonar;
    double range_m;
    bool filled;
  };
  for (const Case& c : {Case{SonarStatus::kUsed, 3.4, false}, Case{SonarStatus::kUsed, 2.02, true},
                        Case{SonarStatus::kMissing, 0.0, true}}) {
    MapStage stage;
    stage.load_prior({prior_pane(1, (10 - k.cx) / k.fx * 2, (90 - k.cx) / k.fx * 2, (140 - k.cy) / k.fy * 2,
                                 (340 - k.cy) / k.fy * 2, 2.0)});
    PipelineResult r;
    r.fused = returns.clone();
    r.mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
    r.sonar = c.sonar;
    r.sonar_range_m = c.range_m;
    CameraPose pose;
    stage.apply_in_place(r, returns, k, 0, pose);
    const int in_window = cv::countNonZero(r.mask(cv::Rect(160, 70, 320, 340)));
    EXPECT_EQ(in_window > 100000, c.filled) << "echo " << c.range_m << " m: " << in_window << " px";
    EXPECT_EQ(stage.last_frame().openings_heard_through, c.filled ? 0 : 1) << "echo " << c.range_m;
  }
}

}  // namespace wall_openings_test
}  // namespace glassfuse
