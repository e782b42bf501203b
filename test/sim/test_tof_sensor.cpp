// The physical ToF sensor model (issue 25): the speckle's size, core and halo come out of the
// image formation, and each effect does what its physics says when switched on or off.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/sim/simulator.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;

// A 4 x 3 m framed pane `distance_m` ahead (its frame outside the image from 0.5 to 3 m), head-on, nothing else; `sensor` is the YAML map.
sim::Scenario facing_pane(double distance_m, const std::string& sensor = "{model: physical}",
                          const std::string& extra_objects = "") {
  const fs::path path = fs::path(::testing::TempDir()) / ("glassfuse_tof_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << "name: tof\nseed: 7\nframes: 1\nrate_hz: 10\nsensor: " << sensor << "\n"
                      << "trajectory:\n  keyframes:\n    - {t: 0, position: [0, 0, 0]}\n"
                      << "objects:\n  - {type: pane, name: pane, centre: [0, 0, " << distance_m
                      << "], size: [4.0, 3.0], frame: 0.06}\n"
                      << extra_objects;
  sim::Scenario s = io::load_scenario(path.string());
  fs::remove(path);
  return s;
}

// Returns at the pane's depth, and saturated pixels, within `radius` of the image's centre.
struct Spot {
  int valid = 0, saturated = 0;
  double radius() const { return std::sqrt((valid + saturated) / M_PI); }
};
Spot spot_of(const sim::SimulatedFrame& f, double depth_m, int radius = 200) {
  Spot s;
  for (int y = 240 - radius; y <= 240 + radius; ++y) {
    for (int x = 320 - radius; x <= 320 + radius; ++x) {
      if (y < 0 || y >= f.depth_mm.rows || x < 0 || x >= f.depth_mm.cols) continue;
      if (std::hypot(x - 320, y - 240) > radius) continue;
      if (f.amplitude.at<uint16_t>(y, x) == 65535) ++s.saturated;
      else if (const int z = f.depth_mm.at<uint16_t>(y, x); z > 0 && std::abs(z * 1e-3 - depth_m) < 0.1) ++s.valid;
    }
  }
  return s;
}

TEST(ToFSensor, TheSpeckleGrowsAsThePaneNearsAndItsCoreSaturates) {
  const sim::SimulatedFrame far = sim::Simulator(facing_pane(3.0)).render(0);
  const sim::SimulatedFrame mid = sim::Simulator(facing_pane(1.5)).render(0);
  const sim::SimulatedFrame near = sim::Simulator(facing_pane(0.5)).render(0);
  const Spot a = spot_of(far, 3.0), b = spot_of(mid, 1.5), c = spot_of(near, 0.5);
  EXPECT_GT(a.radius(), 5.0);
  EXPECT_GT(b.radius(), 1.2 * a.radius());
  EXPECT_GT(c.radius(), 1.2 * b.radius());
  EXPECT_GT(c.saturated, 0);  // the specular peak exceeds the full well close in
  EXPECT_EQ(near.truth.speckle, true);
  EXPECT_GT(near.truth.speckle_saturated_pixels, 0);
  EXPECT_FALSE(near.amplitude.empty());
  // The halo is scattered light: without the lens's tail only the core blur's few pixels remain.
  const sim::SimulatedFrame clean_lens = sim::Simulator(facing_pane(1.5, "{model: physical, scatter_fraction: 0}")).render(0);
  EXPECT_LT(spot_of(clean_lens, 1.5).radius(), 0.5 * b.radius());
}

TEST(ToFSensor, AHigherValidityThresholdLeavesAThinRingAroundTheCore) {
  // A driver that trusts only bright pixels: the valid ring shrinks towards the saturated core.
  const Spot low = spot_of(sim::Simulator(facing_pane(0.6)).render(0), 0.6);
  const Spot high = spot_of(sim::Simulator(facing_pane(0.6, "{model: physical, min_amplitude: 0.1}")).render(0), 0.6);
  const double low_share = std::sqrt(static_cast<double>(low.saturated) / (low.valid + low.saturated));
  const double high_share = std::sqrt(static_cast<double>(high.saturated) / (high.valid + high.saturated));
  EXPECT_GT(high_share, 2.0 * low_share);
  EXPECT_GT(high_share, 0.4);
}

TEST(ToFSensor, WithoutAFullWellNothingSaturates) {
  const sim::SimulatedFrame f = sim::Simulator(facing_pane(0.5, "{model: physical, saturation: false}")).render(0);
  EXPECT_EQ(spot_of(f, 0.5).saturated, 0);
  EXPECT_EQ(cv::countNonZero(f.amplitude == 65535), 0);
}

TEST(ToFSensor, DiffuseAmplitudeFallsWithTheSquareOfTheRange) {
  // A grey wall at 1 m and at 2 m, head-on, no pane; compared at the image centre.
  auto wall = [](double z) {
    return facing_pane(50.0, "{model: physical, scatter_fraction: 0, depth_noise_ref_m: 0}",
                       "  - {type: rectangle, name: wall, centre: [0, 0, " + std::to_string(z) + "], size: [20, 20]}\n");
  };
  const sim::SimulatedFrame one = sim::Simulator(wall(1.0)).render(0), two = sim::Simulator(wall(2.0)).render(0);
  const double a1 = one.amplitude.at<uint16_t>(240, 320), a2 = two.amplitude.at<uint16_t>(240, 320);
  EXPECT_NEAR(a1 / a2, 4.0, 0.1);
  EXPECT_NEAR(one.depth_mm.at<uint16_t>(240, 320), 1000, 1);
}

TEST(ToFSensor, MultipathInAnInsideCornerReadsFartherThanTheWall) {
  // A corner of two walls 1 m away: light bounced off one wall onto the other comes back over a
  // longer path, so the summed phasor reads deeper than the wall itself (ToF's corner error).
  const std::string corner =
      "  - {type: rectangle, name: left, centre: [-0.5, 0, 1.5], size: [1.42, 3], yaw_deg: -45}\n"
      "  - {type: rectangle, name: right, centre: [0.5, 0, 1.5], size: [1.42, 3], yaw_deg: 45}\n";
  const auto without = sim::Simulator(facing_pane(50.0, "{model: physical, multipath_strength: 0, depth_noise_ref_m: 0}", corner)).render(0);
  const auto with = sim::Simulator(facing_pane(50.0, "{model: physical, depth_noise_ref_m: 0}", corner)).render(0);
  double bias = 0;
  int n = 0;
  for (int x = 250; x < 390; x += 10) {
    const int a = without.depth_mm.at<uint16_t>(240, x), b = with.depth_mm.at<uint16_t>(240, x);
    if (a > 0 && b > 0) {
      bias += b - a;
      ++n;
    }
  }
  ASSERT_GT(n, 5);
  EXPECT_GT(bias / n, 2.0);  // mm, deeper with multipath
}

TEST(ToFSensor, DoubleGlazingsTwoReturnsMixIntoOneSpotBetweenThem) {
  // Two surfaces 3 cm apart return one spot; its returns read between the two depths (their phasors
  // add), and it is brighter than a single pane's.
  const sim::SimulatedFrame single = sim::Simulator(facing_pane(1.0)).render(0);
  const sim::SimulatedFrame unit = sim::Simulator(facing_pane(1.0, "{model: physical, double_glazing_gap_m: 0.03}")).render(0);
  double sum = 0;
  int n = 0;
  for (int y = 230; y <= 250; ++y) {
    for (int x = 305; x <= 335; ++x) {
      const int z = unit.depth_mm.at<uint16_t>(y, x);
      if (z > 0) {
        sum += z;
        ++n;
      }
    }
  }
  ASSERT_GT(n, 50);
  EXPECT_GT(sum / n, 1003.0);
  EXPECT_LT(sum / n, 1027.0);
  EXPECT_GT(spot_of(unit, 1.015).radius(), spot_of(single, 1.0).radius());
}

TEST(ToFSensor, TheRadiusLawModelStaysAsItWas) {
  // The model option for comparison: no amplitude image, the drawn spot of docs/simulator.md.
  const sim::SimulatedFrame f = sim::Simulator(facing_pane(1.0, "{model: radius_law}")).render(0);
  EXPECT_TRUE(f.amplitude.empty());
  EXPECT_NEAR(f.truth.speckle_radius_px, 26.0, 0.5);
}

TEST(ToFSensor, AnOverrideWithoutAModelKeepsTheScenariosModel) {
  // A suite row's `sensor:` sweeps one parameter of its scenario's physical model.
  sim::ToFSensorModel model;
  model.kind = sim::SensorModelKind::kPhysical;
  io::read_sensor_model("row", YAML::Load("{scatter_fraction: 0.15}"), model);
  EXPECT_EQ(model.kind, sim::SensorModelKind::kPhysical);
  EXPECT_DOUBLE_EQ(model.scatter_fraction, 0.15);
  io::read_sensor_model("row", YAML::Load("{model: radius_law}"), model);
  EXPECT_EQ(model.kind, sim::SensorModelKind::kRadiusLaw);
}

TEST(ToFSensor, ScenarioRefusesAnUnphysicalSensor) {
  EXPECT_THROW(facing_pane(1.0, "{model: physical, scatter_exponent: 2.0}"), io::ScenarioError);
  EXPECT_THROW(facing_pane(1.0, "{model: sharp}"), io::ScenarioError);
  EXPECT_THROW(facing_pane(1.0, "{model: physical, scatter_fraction: .nan}"), io::ScenarioError);
}

}  // namespace
}  // namespace glassfuse::test
