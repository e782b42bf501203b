#include <gtest/gtest.h>

#include <vector>

#include <cmath>

#include "glassfuse/reprojection.hpp"
#include "synthetic.hpp"

namespace glassfuse::test {
namespace {

// A pane at perpendicular distance D from the camera with unit normal n (pointing away from the
// camera): n . X = D. The specular return comes from its closest point D n.
struct AnalyticPane {
  Eigen::Vector3d n;
  double distance;
  double depth_at(double u, double v, const CameraIntrinsics& k) const {
    const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
    return distance / n.dot(ray);
  }
  cv::Point2f speckle(const CameraIntrinsics& k) const {
    return {static_cast<float>(k.fx * n.x() / n.z() + k.cx), static_cast<float>(k.fy * n.y() / n.z() + k.cy)};
  }
};

AnalyticPane yawed_pitched(double yaw_deg, double pitch_deg, double distance) {
  const double yaw = yaw_deg * M_PI / 180.0, pitch = pitch_deg * M_PI / 180.0;
  Eigen::Vector3d n(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
  return {n.normalized(), distance};
}

TEST(Reprojection, PlaneFillReproducesAYawedAndPitchedPaneWithinOneMillimetre) {
  const CameraIntrinsics k = vga_intrinsics();
  const AnalyticPane pane = yawed_pitched(10.0, 5.0, 1.8);
  const cv::Point2f speckle = pane.speckle(k);
  const double speckle_depth = pane.depth_at(speckle.x, speckle.y, k);
  ReprojectionParams params;
  params.mode = FillMode::kPlane;
  const PaneDepth fill(speckle, speckle_depth, k, params);
  double worst = 0;
  for (int v = 0; v < 480; v += 7) {
    for (int u = 0; u < 640; u += 7) {
      worst = std::max(worst, std::abs(fill.at(u, v) - pane.depth_at(u, v, k)));
    }
  }
  EXPECT_LT(worst, 1e-3) << "worst error " << worst << " m";

  const PanePlane plane = pane_from_speckle(speckle, speckle_depth, k);
  EXPECT_NEAR(plane.normal.dot(-pane.n), 1.0, 1e-6);  // normal points back at the camera
  EXPECT_NEAR(plane.offset, -1.8, 1e-4);
}

TEST(Reprojection, PaperFillIsTheHorizontalFirstOrderGradient) {
  const CameraIntrinsics k = vga_intrinsics();
  const AnalyticPane pane = yawed_pitched(10.0, 0.0, 1.8);
  const cv::Point2f speckle = pane.speckle(k);
  const double depth = pane.depth_at(speckle.x, speckle.y, k);
  ReprojectionParams params;
  params.mode = FillMode::kPaper;
  const PaneDepth fill(speckle, depth, k, params);
  // Exact at the speckle, slope -depth * xs / fx per pixel, constant down a column.
  EXPECT_NEAR(fill.at(cvRound(speckle.x), 100), depth, 2e-3);
  const double xs = (speckle.x - k.cx) / k.fx;
  EXPECT_NEAR(fill.at(400, 240) - fill.at(300, 240), -depth * xs * 100.0 / k.fx, 1e-4);
  EXPECT_FLOAT_EQ(fill.at(400, 10), fill.at(400, 470));
  // ...and a first-order model: near the speckle it matches the pane to a few mm, far off it does not.
  EXPECT_NEAR(fill.at(cvRound(speckle.x) + 20, 240), pane.depth_at(cvRound(speckle.x) + 20, 240, k), 3e-3);
  EXPECT_GT(std::abs(fill.at(20, 240) - pane.depth_at(20, 240, k)), 0.01);
}

TEST(Reprojection, RaysThatMissThePaneAreLeftEmpty) {
  const CameraIntrinsics k = vga_intrinsics();
  ReprojectionParams params;
  params.max_depth_m = 3.0;
  // A pane seen at 60 deg off axis: rays on the far side run away from it or beyond 3 m.
  const cv::Point2f speckle(static_cast<float>(k.cx + k.fx * std::tan(60.0 * M_PI / 180.0)), 240.f);
  const PaneDepth fill(speckle, 1.0, k, params);
  EXPECT_EQ(fill.at(0, 240), 0.f);
}

TEST(Reprojection, SpanEqualsThePixelByPixelDepth) {
  // The fill's vectorised row equals at() bit for bit, in both modes, with rays that miss the pane
  // (60 deg off axis) and pixels beyond max_depth_m.
  const CameraIntrinsics k = vga_intrinsics();
  for (const FillMode mode : {FillMode::kPlane, FillMode::kPaper}) {
    ReprojectionParams params;
    params.mode = mode;
    params.max_depth_m = 3.0;
    for (const cv::Point2f speckle : {cv::Point2f(320.f, 240.f), cv::Point2f(600.f, 30.f),
                                      cv::Point2f(static_cast<float>(k.cx + k.fx * std::tan(60.0 * M_PI / 180.0)), 240.f)}) {
      const PaneDepth fill(speckle, 1.7, k, params);
      std::vector<float> row(640);
      int empty = 0;
      for (int v = 0; v < 480; v += 7) {
        fill.span(v, 3, 640, row.data());
        for (int u = 3; u < 640; ++u) {
          ASSERT_EQ(row[static_cast<size_t>(u - 3)], fill.at(u, v)) << "mode " << fill_mode_name(mode) << " at " << u << "," << v;
          empty += fill.at(u, v) == 0.f ? 1 : 0;
        }
      }
      if (mode == FillMode::kPlane && speckle.x > 640.f) {
        EXPECT_GT(empty, 1000);  // the misses were exercised
      }
    }
  }
}

}  // namespace
}  // namespace glassfuse::test
