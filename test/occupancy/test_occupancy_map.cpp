// The occupancy map from depth frames: a wall the raw depth sees is occupied and the space before it
// free; a pane (no return in the raw depth, the pane's depth in the fused one) is occupied only in
// the fused map, and remembered as glass; OctoMap's own reader gets the same cells back.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "glassfuse/occupancy/map_figure.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"

namespace glassfuse::occupancy {
namespace {

constexpr int kWidth = 160, kHeight = 120;
const CameraIntrinsics kIntrinsics{150.0, 150.0, 79.5, 59.5};

// A fronto-parallel plane at `z` metres over the whole image, and a square hole of `hole` px in the
// middle (no return there: glass in the raw depth).
cv::Mat plane(float z, int hole = 0) {
  cv::Mat depth(kHeight, kWidth, CV_32FC1, cv::Scalar(z));
  if (hole > 0) depth(cv::Rect(kWidth / 2 - hole / 2, kHeight / 2 - hole / 2, hole, hole)).setTo(0);
  return depth;
}

OccupancyParams params() {
  OccupancyParams p;
  p.stride = 2;
  return p;
}

TEST(OccupancyMap, AWallSeenInTheRawDepthIsOccupiedAndTheSpaceBeforeItFree) {
  OccupancyMap map(params());
  const auto stats = map.integrate(plane(2.0f), cv::Mat(), kIntrinsics, CameraPose{});
  EXPECT_EQ(stats.rays, static_cast<size_t>(kWidth / 2 * kHeight / 2));
  EXPECT_EQ(stats.returns, stats.rays);
  EXPECT_TRUE(map.occupied_at(0.0, 0.0, 2.0));
  EXPECT_TRUE(map.occupied_at(0.5, 0.3, 2.0));
  EXPECT_FALSE(map.occupied_at(0.0, 0.0, 1.0));
  const auto* free_node = map.tree().search(0.0, 0.0, 1.0);
  ASSERT_NE(free_node, nullptr) << "the ray's cells are known, not unknown";
  EXPECT_LT(free_node->getOccupancy(), 0.5);
  EXPECT_EQ(map.tree().search(0.0, 0.0, 2.6), nullptr) << "behind the wall stays unknown";
}

TEST(OccupancyMap, APaneIsOccupiedOnlyFromTheFusedDepthAndRememberedAsGlass) {
  // The raw depth: a wall at 3 m with a 40 px hole where the pane (at 1.5 m) returns nothing.
  const cv::Mat raw = plane(3.0f, 40);
  cv::Mat fused = raw.clone(), mask = cv::Mat::zeros(raw.size(), CV_8UC1);
  const cv::Rect pane(kWidth / 2 - 20, kHeight / 2 - 20, 40, 40);
  fused(pane).setTo(1.5f);
  mask(pane).setTo(255);
  OccupancyMap baseline(params()), ours(params());
  for (int i = 0; i < 3; ++i) {
    baseline.integrate(raw, cv::Mat(), kIntrinsics, CameraPose{});
    ours.integrate(fused, mask, kIntrinsics, CameraPose{});
  }
  EXPECT_FALSE(baseline.occupied_at(0.0, 0.0, 1.5)) << "the raw depth frees the pane's cells";
  EXPECT_TRUE(ours.occupied_at(0.0, 0.0, 1.5));
  EXPECT_TRUE(baseline.occupied_at(1.0, 0.0, 3.0));
  EXPECT_TRUE(ours.occupied_at(1.0, 0.0, 3.0));
  size_t glass = 0, opaque = 0;
  for (const auto& c : ours.occupied_cells()) {
    (c.glass ? glass : opaque) += 1;
    if (c.glass) {
      EXPECT_NEAR(c.z, 1.5, 0.05);
    }
  }
  EXPECT_GT(glass, 20u);
  EXPECT_GT(opaque, 1000u);
  for (const auto& c : baseline.occupied_cells()) {
    EXPECT_FALSE(c.glass);
  }
}

// Issue 11's extra false cells on the Vicon handheld flight: a mixed pixel behind a pane (frame 0,
// before the pane was filled), then frames that fill the pane while the raw depth sees the wall
// behind it through the glass. Without the raw depth the fill hides the stray cell from every later
// ray and it stays occupied; with it the rays through the glass free it, as in the raw map.
TEST(OccupancyMap, ReturnsSeenThroughAFilledPaneFreeTheSpaceBehindIt) {
  cv::Mat stray = plane(3.0f);
  stray(cv::Rect(kWidth / 2 - 4, kHeight / 2 - 4, 8, 8)).setTo(2.27f);  // a flying pixel between pane and wall
  const cv::Mat raw = plane(3.0f);  // the wall behind, through the glass
  cv::Mat fused = raw.clone(), mask = cv::Mat::zeros(raw.size(), CV_8UC1);
  const cv::Rect pane(kWidth / 2 - 20, kHeight / 2 - 20, 40, 40);
  fused(pane).setTo(1.52f);
  mask(pane).setTo(255);
  OccupancyMap hidden(params()), through(params());
  for (OccupancyMap* map : {&hidden, &through}) map->integrate(stray, cv::Mat(), kIntrinsics, CameraPose{});
  ASSERT_TRUE(hidden.occupied_at(0.0, 0.0, 2.27));
  IntegrationStats stats;
  for (int i = 0; i < 5; ++i) {
    hidden.integrate(fused, mask, kIntrinsics, CameraPose{});
    stats = through.integrate(fused, mask, kIntrinsics, CameraPose{}, raw);
  }
  EXPECT_EQ(stats.through_glass, stats.glass_returns) << "every glass pixel has the wall behind it";
  EXPECT_EQ(stats.glass_returns, 20u * 20u);
  EXPECT_TRUE(hidden.occupied_at(0.0, 0.0, 2.27)) << "the cause: the fill occludes the stray cell";
  EXPECT_FALSE(through.occupied_at(0.0, 0.0, 2.27)) << "the rays through the glass free it";
  EXPECT_TRUE(through.occupied_at(0.0, 0.0, 1.52)) << "the pane stays occupied";
  EXPECT_TRUE(through.occupied_at(0.0, 0.0, 3.0)) << "and the wall behind it is mapped";
  for (const auto& c : through.occupied_cells()) {
    if (std::abs(c.z - 1.52) < 0.05 && std::abs(c.x) < 0.1 && std::abs(c.y) < 0.1) {
      EXPECT_TRUE(c.glass);
    }
  }
  // A wall behind the glass beyond the range (5 m, range 4 m) frees up to the range, as in the raw map
  // (on the no-return grid: every ray here).
  OccupancyParams every_ray = params();
  every_ray.no_return_stride = every_ray.stride;
  OccupancyMap beyond_range(every_ray);
  beyond_range.integrate(stray, cv::Mat(), kIntrinsics, CameraPose{});
  for (int i = 0; i < 5; ++i) beyond_range.integrate(fused, mask, kIntrinsics, CameraPose{}, plane(5.0f));
  EXPECT_FALSE(beyond_range.occupied_at(0.0, 0.0, 2.27));
  EXPECT_TRUE(beyond_range.occupied_at(0.0, 0.0, 1.52));
  // A raw depth of another size is refused.
  EXPECT_THROW(through.integrate(fused, mask, kIntrinsics, CameraPose{}, cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.f))),
               std::invalid_argument);
}

TEST(OccupancyMap, NoReturnFreesUpToTheRangeAndBeyondRangeMarksNothing) {
  OccupancyParams p = params();
  p.max_range_m = 3.0;
  OccupancyMap map(p);
  const auto stats = map.integrate(plane(5.0f), cv::Mat(), kIntrinsics, CameraPose{});
  EXPECT_EQ(stats.returns, 0u);
  EXPECT_EQ(stats.free_rays, stats.rays);
  EXPECT_TRUE(map.occupied_cells().empty());
  EXPECT_NE(map.tree().search(0.0, 0.0, 2.5), nullptr);
  p.free_no_return = false;
  OccupancyMap strict(p);
  strict.integrate(plane(0.0f), cv::Mat(), kIntrinsics, CameraPose{});
  EXPECT_EQ(strict.tree().size(), 0u) << "without free_no_return a frame of no returns adds nothing";
}

TEST(OccupancyMap, ThePoseMovesTheCellsIntoTheWorldFrame) {
  OccupancyMap map(params());
  CameraPose pose;
  pose.position = Eigen::Vector3d(1.0, 0.0, 0.5);
  pose.orientation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());  // camera z looks along world +x
  map.integrate(plane(2.0f), cv::Mat(), kIntrinsics, pose);
  EXPECT_TRUE(map.occupied_at(3.0, 0.0, 0.5));
  EXPECT_FALSE(map.occupied_at(1.0, 0.0, 2.5));
}

TEST(OccupancyMap, OctomapsOwnReaderGetsTheSameCellsBack) {
  OccupancyMap map(params());
  cv::Mat fused = plane(2.5f);
  fused(cv::Rect(10, 10, 30, 30)).setTo(1.2f);
  map.integrate(fused, cv::Mat(), kIntrinsics, CameraPose{});
  std::istringstream bt(map.bt_file());
  octomap::OcTree from_file(0.1);
  ASSERT_TRUE(from_file.readBinary(bt));
  std::istringstream data(map.binary_data());
  octomap::OcTree from_data(map.parameters().resolution_m);
  from_data.readBinaryData(data);
  EXPECT_DOUBLE_EQ(from_file.getResolution(), map.parameters().resolution_m);
  size_t compared = 0;
  for (const auto& c : map.occupied_cells()) {
    for (const octomap::OcTree* tree : {&from_file, &from_data}) {
      const auto* node = tree->search(c.x, c.y, c.z);
      ASSERT_NE(node, nullptr);
      EXPECT_TRUE(tree->isNodeOccupied(node));
    }
    ++compared;
  }
  EXPECT_GT(compared, 1000u);
  size_t occupied_read = 0;
  for (auto it = from_data.begin_leafs(); it != from_data.end_leafs(); ++it) {
    if (from_data.isNodeOccupied(*it)) occupied_read += 1;
  }
  EXPECT_GT(occupied_read, 0u);
}

// Debian's liboctomap prints " done." on stderr (fprintf, its debug output) for every .bt its
// writeBinaryConst() writes: stray lines in map's and mapper's output. bt_file() writes the same
// bytes without it.
TEST(OccupancyMap, ABtFileIsOctomapsOwnAndWritingItPrintsNothing) {
  OccupancyMap map(params());
  map.integrate(plane(2.5f), cv::Mat(), kIntrinsics, CameraPose{});
  const std::string path = (std::filesystem::path(::testing::TempDir()) / ("bt_stderr_" + std::to_string(::getpid()))).string();
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  FILE* file = std::fopen(path.c_str(), "w");
  ::dup2(::fileno(file), STDERR_FILENO);
  const std::string bt = map.bt_file();
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::fclose(file);
  EXPECT_EQ(std::filesystem::file_size(path), 0u) << "something was printed while writing the .bt";
  std::ostringstream octomaps;
  ASSERT_TRUE(map.tree().writeBinaryConst(octomaps));
  EXPECT_EQ(bt, octomaps.str());
  EXPECT_GT(bt.size(), 100u);
}

TEST(OccupancyMap, BadInputIsRefusedWithTheReason) {
  OccupancyMap map(params());
  EXPECT_THROW(map.integrate(cv::Mat(kHeight, kWidth, CV_16UC1), cv::Mat(), kIntrinsics, CameraPose{}),
               std::invalid_argument);
  EXPECT_THROW(map.integrate(plane(1.0f), cv::Mat(3, 3, CV_8UC1), kIntrinsics, CameraPose{}), std::invalid_argument);
  CameraPose nan_pose;
  nan_pose.position.x() = std::nan("");
  EXPECT_THROW(map.integrate(plane(1.0f), cv::Mat(), kIntrinsics, nan_pose), std::invalid_argument);
  OccupancyParams p;
  p.stride = 0;
  EXPECT_EQ(validate(p), "occupancy.stride: 0 is outside [1, 64]");
  EXPECT_THROW(OccupancyMap{p}, std::invalid_argument);
  p = {};
  p.resolution_m = -1;
  EXPECT_NE(validate(p).find("resolution_m"), std::string::npos);
  // NaN depth is no return, not a crash.
  cv::Mat nan_depth = plane(std::nanf(""));
  EXPECT_EQ(map.integrate(nan_depth, cv::Mat(), kIntrinsics, CameraPose{}).returns, 0u);
}

TEST(MapFigure, GlassIsDrawnApartFromOpaqueCells) {
  const std::vector<FigurePanel> panels{{"a", {{0, 0, 1, false}, {0.5, 0, 1, false}}}, {"b", {{0, 0, 1, true}}}};
  const cv::Mat top = render_figure(panels, FigureView::kTop, 0.05, 4);
  ASSERT_EQ(top.type(), CV_8UC3);
  int blue = 0, grey = 0;
  for (int r = 0; r < top.rows - kMapLegendHeight; ++r) {  // the panels, not the legend's swatches
    for (int c = 0; c < top.cols; ++c) {
      const auto px = top.at<cv::Vec3b>(r, c);
      if (px == cv::Vec3b(230, 120, 20)) ++blue;
      if (px[0] == px[1] && px[1] == px[2] && px[0] < 210) ++grey;
    }
  }
  EXPECT_EQ(blue, 16) << "one glass cell, 4x4 px";
  EXPECT_GE(grey, 32) << "two opaque cells (and the title text)";
}

// The views explain themselves: tick labels in metres, a scale bar, the camera's path and a legend
// whose swatches are the panels' colours.
TEST(MapFigure, AxesScaleBarTrajectoryAndLegendAreDrawn) {
  std::vector<OccupiedCell> wall;
  for (int i = 0; i <= 60; ++i) wall.push_back({-1.5 + 0.05 * i, 0, 3.0, i >= 20 && i < 40});  // glass in its middle
  const std::vector<Eigen::Vector3d> path{{0, 0, 0}, {0.2, 0, 1.0}, {0.1, 0, 2.0}};
  const cv::Mat top = render_figure({{"fused", wall}}, FigureView::kTop, 0.05, 4, path);
  const cv::Mat bare = render_figure({{"fused", wall}}, FigureView::kTop, 0.05, 4);
  const auto count = [](const cv::Mat& image, const cv::Rect& area, const cv::Vec3b& colour) {
    int n = 0;
    for (int r = area.y; r < area.y + area.height; ++r) {
      for (int c = area.x; c < area.x + area.width; ++c) n += image.at<cv::Vec3b>(r, c) == colour ? 1 : 0;
    }
    return n;
  };
  const cv::Rect legend(0, top.rows - kMapLegendHeight, top.cols, kMapLegendHeight);
  const cv::Rect panels(0, 0, top.cols, top.rows - kMapLegendHeight);
  EXPECT_GE(count(top, legend, {230, 120, 20}), 14 * 14) << "the glass swatch";
  EXPECT_GE(count(top, legend, {120, 120, 120}), 14 * 14) << "the opaque swatch";
  EXPECT_GT(count(top, legend, {0, 0, 220}), 20) << "the camera path's swatch";
  EXPECT_EQ(count(bare, {0, bare.rows - kMapLegendHeight, bare.cols, kMapLegendHeight}, {0, 0, 220}), 0)
      << "no path, no path swatch";
  EXPECT_GT(count(top, panels, {0, 0, 220}), 100) << "the path drawn over 2 m";
  // Black ink below the plot (tick labels, axis name), and the 1 m scale bar in the legend: a
  // 3 px line of 80 px (1 m at 4 px per 5 cm cell).
  int ink_below = 0;
  for (int r = panels.height - 40; r < panels.height; ++r) {
    for (int c = 0; c < top.cols; ++c) ink_below += top.at<cv::Vec3b>(r, c)[0] < 60 ? 1 : 0;
  }
  EXPECT_GT(ink_below, 100);
  int longest = 0;
  for (int r = legend.y; r < legend.y + legend.height; ++r) {
    int run = 0;
    for (int c = 0; c < top.cols; ++c) {
      run = top.at<cv::Vec3b>(r, c) == cv::Vec3b(0, 0, 0) ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  EXPECT_EQ(longest, 80) << "the scale bar: 1 m";
}

}  // namespace
}  // namespace glassfuse::occupancy
