#pragma once
// A simulated flight: the scene, the sensors' models and the camera's trajectory. Plain data; read
// from YAML by io::load_scenario (config/scenarios/*.yaml, documented in docs/simulator.md).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "glassfuse/sim/tof_sensor.hpp"

namespace glassfuse::sim {

struct CameraModel {
  int width = 640;
  int height = 480;
  double hfov_deg = 56.0;  // PMD Flexx2 VGA
  double vfov_deg = 44.0;
};

struct TofModel {
  double min_range_m = 0.1;
  double max_range_m = 4.0;          // beyond: no return
  double noise_a_m = 0.002;          // sigma = a + b z^2
  double noise_b_per_m = 0.0015;
  double grazing_deg = 78.0;         // incidence beyond this: no return
  double mixed_pixel_probability = 0.3;  // at depth edges > mixed_edge_m
  double mixed_edge_m = 0.3;
  double glass_transmit_range_m = 3.0;   // what lies behind glass shows up to this depth
  double dropout_probability = 0.002;    // random missing pixels
};

// The specular return of the camera's own illuminator, mirrored in a pane (docs/simulator.md,
// "The speckle"): a glare halo around the mirror image of the illuminator, whose intensity falls as
// 1/(2d)^2, saturated (invalid) where it exceeds the full well, thinning out in dropouts where it
// falls to the sensor's validity threshold.
struct SpeckleModel {
  double radius_px_at_1m = 26.0;     // outer radius at d = 1 m, on axis: R = radius_px_at_1m / d^exponent
  double exponent = 0.75;            // 2 / (halo fall-off exponent k): 1.0 for a 1/r^2 halo, 0.5 for 1/r^4
  double radius_jitter = 0.06;       // relative, per frame (exposure, pane vibration)
  double max_range_m = 4.0;          // no speckle beyond (the ToF's range)
  double core_range_m = 1.75;        // the peak reaches the full well at this distance: saturated core closer
  double core_fraction = 0.6;        // core radius / R in the close-range limit = (I_min / I_sat)^(exponent/2)
  double rim_irregularity = 0.10;    // relative sigma of the rim's radius over angle (harmonics 2..5, per frame)
  double edge_snr = 5.0;             // per-pixel amplitude SNR at the validity threshold: dropouts near the rim
  double amplitude_filter_px = 3;    // the driver's box filter on amplitude before its validity test (1 = none)
  double off_axis_exponent = 4.0;    // peak falls as cos^m of the angle off the optical axis (relative illumination)
  double illuminator_offset_m = 0.01;  // illuminator beside the lens (+x): the spot sits at the mirror point
  double glass_reflectance = 0.08;   // both surfaces at normal incidence; radius_px_at_1m holds for this
};

struct SonarModel {
  double rate_hz = 20.0;
  double half_angle_deg = 10.0;      // beam half-angle
  double echo_angle_deg = 12.0;      // a surface echoes when hit within this of its normal
  double noise_m = 0.01;
  double step_m = 0.0254;            // MB1020: 1-inch resolution
  double min_range_m = 0.15;
  double max_range_m = 6.45;         // reported when nothing echoes
  double field_of_view_rad = 0.35;
};

struct Keyframe {
  double t_s = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world: x right, y down, z forward
  double yaw_deg = 0;    // about y, positive turns right
  double pitch_deg = 0;  // about x, positive looks up
  double roll_deg = 0;   // about the optical axis, positive banks right (the right side down)
};

struct Jitter {
  double position_m = 0;
  double yaw_deg = 0;
  double pitch_deg = 0;
  double roll_deg = 0;
};

// What the drone's odometry reports (poses.csv): the true pose with a drift that grows with the
// distance travelled (in one random horizontal direction, and a yaw about world y) plus white noise.
struct OdometryModel {
  double drift_fraction = 0;       // position drift per metre travelled (0.01 = 1 %)
  double yaw_drift_deg_per_m = 0;  // heading drift per metre travelled
  double noise_m = 0;              // per-pose position noise, sigma
  double noise_deg = 0;            // per-pose rotation noise about each axis, sigma
};

struct Sticker {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // pane-local, m
  Eigen::Vector2d size = Eigen::Vector2d(0.1, 0.1);
};

// A mirror is opaque, returns no diffuse light and shows the illuminator's spot like a pane does,
// brighter by its reflectance: a second bright blob that is not glass.
enum class Material { kOpaque, kGlass, kMirror };

// A rectangle (pane, wall, floor) or an axis-aligned box.
struct SceneObject {
  enum class Kind { kRectangle, kBox } kind = Kind::kRectangle;
  Material material = Material::kOpaque;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d(1, 1, 0);  // rectangle: width, height; box: x, y, z
  double yaw_deg = 0;    // rectangle orientation; at 0/0 it faces the camera looking along +z
  double pitch_deg = 0;
  std::vector<Sticker> stickers;  // glass only
  double reflectance = 0.9;       // mirrors only: specular reflectance at normal incidence
  std::string name;
};

struct Scenario {
  std::string name;
  std::string description;
  uint64_t seed = 1;
  int frames = 60;
  double rate_hz = 10.0;
  int64_t start_stamp_ns = 1'700'000'000'000'000'000;
  CameraModel camera;
  TofModel tof;
  SpeckleModel speckle;
  ToFSensorModel sensor;  // kind kRadiusLaw: `tof` noise and `speckle` draw the image; kPhysical: this model
  SonarModel sonar;
  std::vector<Keyframe> keyframes;
  Jitter jitter;
  OdometryModel odometry;
  std::vector<SceneObject> objects;
};

}  // namespace glassfuse::sim
