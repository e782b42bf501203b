// The simulator's physical speckle model (docs/simulator.md, "The speckle"), measured back from
// rendered depth images: not from the simulator's own bookkeeping and never through the detector.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/frame_truth.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/sim/simulator.hpp"
#include "glassfuse/sim/speckle.hpp"

namespace glassfuse {
namespace {

namespace fs = std::filesystem;

sim::Scenario scenario(const std::string& name) {
  sim::Scenario s = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/" + name);
  s.jitter = sim::Jitter{};  // poses exactly on the trajectory
  return s;
}

struct MeasuredSpot {
  double radius = 0;  // outermost 1-px annulus in which at least half the pixels have the pane's depth
  double core = 0;    // innermost such annulus: the saturated hole inside
};

// The spot on a head-on pane at depth `pane_m`: pixels within 5 cm of that depth around their
// centroid, within `window` px of the image centre (the frame, at the same depth, lies further out).
MeasuredSpot measure(const cv::Mat& depth_mm, double pane_m, double window) {
  const double cx = (depth_mm.cols - 1) / 2.0, cy = (depth_mm.rows - 1) / 2.0;
  auto on_pane = [&](int v, int u) {
    const int z = depth_mm.at<uint16_t>(v, u);
    return z > 0 && std::abs(z * 0.001 - pane_m) < 0.05;
  };
  double su = 0, sv = 0;
  int n = 0;
  for (int v = 0; v < depth_mm.rows; ++v) {
    for (int u = 0; u < depth_mm.cols; ++u) {
      if (std::hypot(u - cx, v - cy) <= window && on_pane(v, u)) {
        su += u;
        sv += v;
        ++n;
      }
    }
  }
  MeasuredSpot m;
  if (n == 0) return m;
  const double uc = su / n, vc = sv / n;
  const int rings = static_cast<int>(window);
  std::vector<int> valid(static_cast<size_t>(rings) + 1, 0), all(static_cast<size_t>(rings) + 1, 0);
  for (int v = 0; v < depth_mm.rows; ++v) {
    for (int u = 0; u < depth_mm.cols; ++u) {
      const int r = static_cast<int>(std::hypot(u - uc, v - vc));
      if (r > rings) continue;
      ++all[static_cast<size_t>(r)];
      valid[static_cast<size_t>(r)] += on_pane(v, u);
    }
  }
  bool inside = false;
  for (int r = 0; r <= rings; ++r) {
    const bool mostly = all[static_cast<size_t>(r)] > 0 && 2 * valid[static_cast<size_t>(r)] >= all[static_cast<size_t>(r)];
    if (mostly && !inside) {
      m.core = r;
      inside = true;
    }
    if (mostly) m.radius = r + 1;
  }
  return m;
}

class SweepRadiusLaw : public ::testing::TestWithParam<std::pair<const char*, double>> {};

TEST_P(SweepRadiusLaw, RenderedSpeckleShrinksAsTheLawSaysAndSaturatesOnlyClose) {
  sim::Scenario s = scenario(GetParam().first);
  const double exponent = GetParam().second;
  ASSERT_DOUBLE_EQ(s.speckle.exponent, exponent);
  s.speckle.radius_jitter = 0;  // the law itself; the rim stays irregular and the edge noisy
  const sim::Simulator simulator(s);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const int frame : {0, 4, 9, 14, 19, 24, 28}) {
    const double d = 3.45 - 0.1 * frame;  // the sweep: 1 m/s from 3.45 m
    const sim::SimulatedFrame f = simulator.render(frame);
    ASSERT_EQ(f.speckles, 1) << "d = " << d;
    EXPECT_NEAR(f.truth.distance_m, d, 1e-6);
    const double window = std::min(220.0, 0.8 * simulator.intrinsics().fy * 0.5 / d);
    const MeasuredSpot m = measure(f.depth_mm, d, window);
    const double expected = 26.0 / std::pow(d, exponent);
    EXPECT_NEAR(m.radius, expected, 0.15 * expected + 1.5) << "d = " << d;
    if (d < 1.2) {
      EXPECT_GT(m.core, 0.25 * m.radius) << "d = " << d << ": a saturated core inside 1.75 m";
    } else if (d > 1.9) {
      EXPECT_LE(m.core, 1.0) << "d = " << d << ": no core beyond 1.75 m";
    }
    sx += std::log(d);
    sy += std::log(m.radius);
    sxx += std::log(d) * std::log(d);
    sxy += std::log(d) * std::log(m.radius);
    ++n;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double at_1m = std::exp((sy - slope * sx) / n);
  EXPECT_NEAR(-slope, exponent, 0.08);
  EXPECT_NEAR(at_1m, 26.0, 2.6);
}

INSTANTIATE_TEST_SUITE_P(Exponents, SweepRadiusLaw,
                         ::testing::Values(std::make_pair("sweep_head_on_exp050.yaml", 0.5),
                                           std::make_pair("sweep_head_on_exp100.yaml", 1.0)),
                         [](const auto& info) { return info.param.second < 0.75 ? "exponent_0_5" : "exponent_1_0"; });

TEST(SpeckleModel, CoreGrowsFromNothingAtTheSaturationRange) {
  sim::SpeckleModel model;
  EXPECT_EQ(sim::speckle_shape(model, model.core_range_m * 1.01, 0, model.glass_reflectance).core_px, 0.0);
  const double near = sim::speckle_shape(model, 0.5, 0, model.glass_reflectance).core_px;
  const double mid = sim::speckle_shape(model, 1.2, 0, model.glass_reflectance).core_px;
  EXPECT_GT(mid, 0.0);
  EXPECT_GT(near, mid);
  const sim::SpeckleShape shape = sim::speckle_shape(model, 0.5, 0, model.glass_reflectance);
  EXPECT_LT(shape.core_px, model.core_fraction * shape.radius_px);
  // Off axis the relative illumination dims it; a mirror ten times brighter widens it by 10^(p/2).
  EXPECT_LT(sim::speckle_shape(model, 1.0, 0.4, model.glass_reflectance).radius_px, shape.radius_px);
  EXPECT_NEAR(sim::speckle_shape(model, 1.0, 0, 10 * model.glass_reflectance).radius_px,
              26.0 * std::pow(10.0, model.exponent / 2), 1e-9);
}

TEST(SpeckleModel, MirrorPointIsHalfTheIlluminatorOffsetFromTheFoot) {
  const Eigen::Vector3d p = sim::mirror_point(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.01, 0, 0),
                                              Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR(p.x(), 0.005, 1e-12);
  EXPECT_NEAR(p.z(), 2.0, 1e-12);
}

TEST(SpeckleModel, OrbitTruthHasTheYawAndTheSpeckleMovesOffCentre) {
  const sim::Simulator simulator(scenario("orbit_yaw_0_20.yaml"));
  const sim::SimulatedFrame head_on = simulator.render(0), turned = simulator.render(20);
  EXPECT_NEAR(head_on.truth.yaw_deg, 0.0, 0.01);
  EXPECT_NEAR(std::abs(turned.truth.yaw_deg), 20.0, 0.3);
  EXPECT_NEAR(turned.truth.distance_m, 1.5 * std::cos(20 * M_PI / 180), 0.01);
  ASSERT_TRUE(turned.truth.speckle);
  // The speckle sits where the camera's perpendicular meets the pane: fx tan(20 deg) from the centre.
  EXPECT_NEAR(std::abs(turned.truth.speckle_u - simulator.intrinsics().cx), simulator.intrinsics().fx * std::tan(20 * M_PI / 180),
              8.0);
}

TEST(SpeckleModel, GlassSeenAtGrazingAnglesHasNoSpeckle) {
  const sim::Simulator simulator(scenario("glass_corridor.yaml"));
  for (const int frame : {0, 10, 20}) {
    const sim::SimulatedFrame f = simulator.render(frame);
    EXPECT_GT(cv::countNonZero(f.gt_mask), 10000) << "frame " << frame << " sees the glass walls";
    EXPECT_EQ(f.speckles, 0) << "frame " << frame;
  }
}

TEST(SpeckleModel, MirrorShowsABrightSpotThatIsNotGlass) {
  const sim::Simulator simulator(scenario("mirror_no_glass.yaml"));
  const sim::SimulatedFrame f = simulator.render(10);
  EXPECT_EQ(f.mirror_spots, 1);
  EXPECT_EQ(f.speckles, 0);
  EXPECT_EQ(cv::countNonZero(f.gt_mask), 0);
  EXPECT_TRUE(f.truth.pane.empty());
}

TEST(FrameTruthFile, RoundTripsAndRefusesBadNumbersWithTheLine) {
  const fs::path dir = fs::path(::testing::TempDir()) / "glassfuse_frame_truth";
  fs::create_directories(dir);
  sim::FrameTruth a;
  a.index = 3;
  a.pane = "left pane";
  a.pane_object = 2;
  a.glass_pixels = 1234;
  a.distance_m = 1.25;
  a.yaw_deg = -7.5;
  a.pitch_deg = 1;
  a.speckle = true;
  a.speckle_u = 300.5;
  a.speckle_v = 240;
  a.speckle_radius_px = 20.8;
  sim::FrameTruth none;
  none.index = 4;
  io::write_frame_truth(dir.string(), {a, none});
  const auto rows = io::read_frame_truth(dir.string());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].pane, "left pane");
  EXPECT_DOUBLE_EQ(rows[0].distance_m, 1.25);
  EXPECT_DOUBLE_EQ(rows[0].yaw_deg, -7.5);
  EXPECT_TRUE(std::isnan(rows[0].axis_distance_m));
  EXPECT_TRUE(rows[0].speckle);
  EXPECT_EQ(rows[1].pane_object, -1);
  EXPECT_TRUE(std::isnan(rows[1].distance_m));
  {
    std::ofstream bad(dir / "truth.csv", std::ios::app);
    bad << "5,pane,0,10,far,,,,0,,,0,0,0,0\n";
  }
  try {
    io::read_frame_truth(dir.string());
    FAIL() << "a non-numeric distance was accepted";
  } catch (const io::DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("truth.csv:4: distance_m 'far'"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
  EXPECT_TRUE(io::read_frame_truth(dir.string()).empty()) << "no truth.csv: a real recording";
}

}  // namespace
}  // namespace glassfuse
