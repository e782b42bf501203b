// A quadrotor banks in a turn: `roll_deg` turns the camera about its optical axis. Positive banks
// right (the right side down), so the world turns the other way in the image: what lies to the
// right rises, and a wide pane stands up at 90 deg.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/sim/simulator.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;

// A 1.0 x 0.2 m bar 2 m ahead, `right_m` to the right, nothing else in range.
sim::Scenario banked(double roll_deg, double right_m) {
  const fs::path path = fs::path(::testing::TempDir()) / ("glassfuse_roll_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << "name: roll\nseed: 1\nframes: 1\nrate_hz: 10\n"
                      << "trajectory:\n  keyframes:\n    - {t: 0, position: [0, 0, 0], roll_deg: " << roll_deg << "}\n"
                      << "objects:\n  - {type: box, name: bar, centre: [" << right_m << ", 0, 2.0], size: [1.0, 0.2, 0.1]}\n";
  sim::Scenario s = io::load_scenario(path.string());
  fs::remove(path);
  return s;
}

struct Extent {
  double u = 0, v = 0;  // centroid of the returns
  int width = 0, height = 0;
};

Extent returns_of(const cv::Mat& depth_mm) {
  const cv::Rect box = cv::boundingRect(depth_mm > 0);
  const cv::Moments m = cv::moments(depth_mm > 0, true);
  return {m.m10 / m.m00, m.m01 / m.m00, box.width, box.height};
}

TEST(CameraRoll, BankingRightRaisesWhatLiesToTheRightAndStandsAWideBarUp) {
  const sim::Simulator level_sim(banked(0, 0.6)), right_sim(banked(20, 0.6)), side_sim(banked(90, 0.0)), flat_sim(banked(0, 0.0));
  const Extent level = returns_of(level_sim.render(0).depth_mm);
  const Extent right = returns_of(right_sim.render(0).depth_mm);
  const Extent side = returns_of(side_sim.render(0).depth_mm);
  const double cy = level_sim.intrinsics().cy;
  EXPECT_NEAR(level.v, cy, 3.0);                 // level: the bar is at the camera's height
  EXPECT_GT(level.u, level_sim.intrinsics().cx);  // and to the right
  EXPECT_LT(right.v, cy - 20.0);                 // banked right: the right side of the world rises
  const Extent flat = returns_of(flat_sim.render(0).depth_mm);
  EXPECT_GT(flat.width, 3 * flat.height);        // wide when level
  EXPECT_GT(side.height, 3 * side.width);        // standing up at 90 deg
  // The pose the simulator writes (poses.csv) is the banked one.
  const Eigen::Matrix3d axes = right_sim.pose_at(0.0, 0).rotation;
  EXPECT_NEAR(std::asin(axes(1, 0)) * 180.0 / M_PI, 20.0, 1e-6);  // the camera's x axis points down-right
}

}  // namespace
}  // namespace glassfuse::test
