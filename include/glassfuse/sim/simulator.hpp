#pragma once
// Renders a Scenario frame by frame: ToF depth with glass effects, ground truth, and sonar.
// Deterministic: the same scenario (seed included) gives the same bytes.
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "glassfuse/depth_image.hpp"
#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/sim/frame_truth.hpp"
#include "glassfuse/sim/geometry.hpp"
#include "glassfuse/sim/scenario.hpp"
#include "glassfuse/sim/speckle.hpp"

namespace glassfuse::sim {

struct Pose {
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation;  // camera to world
};

struct SimulatedFrame {
  int64_t stamp_ns = 0;
  cv::Mat depth_mm;      // CV_16UC1, 0 = no return
  cv::Mat amplitude;     // CV_16UC1 (the physical sensor model only; empty with the radius law):
                         // received amplitude, full well = 65535, saturated pixels 65535
  cv::Mat gt_mask;       // CV_8UC1, 255 = glass (first surface is glass, within ToF range)
  cv::Mat gt_depth_mm;   // CV_16UC1, depth of the first surface, glass included
  int speckles = 0;      // speckles drawn on panes (mirror spots not counted)
  int mirror_spots = 0;  // spots drawn on mirrors
  FrameTruth truth;      // the dominant pane's distance, angle and speckle
};

struct SonarSample {
  int64_t stamp_ns = 0;
  double range_m = 0;
};

class Simulator {
 public:
  explicit Simulator(const Scenario& scenario);

  CameraIntrinsics intrinsics() const { return intrinsics_; }
  int frame_count() const { return scenario_.frames; }
  int64_t frame_stamp_ns(int index) const;
  Pose pose_at(double t_s, uint64_t jitter_key) const;

  SimulatedFrame render(int index) const;
  // Every sonar reading over the flight, at the sonar's own rate.
  std::vector<SonarSample> sonar() const;
  double sonar_range(const Pose& pose, uint64_t key) const;
  // The odometry's pose of every frame, at the frame's stamp (OdometryModel: drift and noise).
  std::vector<CameraPose> odometry() const;

 private:
  struct DrawnSpot {
    double u = 0, v = 0;  // centre, pixels
    SpeckleShape shape;   // nominal
    SpotPixels pixels;
    bool drawn = false;
  };
  // Where the illuminator's mirror image lies on one pane or mirror (docs/simulator.md, "Where").
  struct SpotGeometry {
    bool exists = false;
    bool pane = false;
    double u = 0, v = 0;       // centre, pixels
    double distance_m = 0;     // perpendicular distance of the surface
    double range_m = 0;        // camera to mirror point
    double depth_m = 0;        // z of the mirror point
    double off_axis_rad = 0;
    double reflectance = 0;    // through any pane in front, both passes
  };
  std::vector<SpotGeometry> spot_geometry(const Pose& pose, double max_range_m) const;
  // A drawn spot counts as a speckle (a pane's) or a mirror spot.
  static void count_spot(const SpotGeometry& g, const DrawnSpot& spot, SimulatedFrame& frame) {
    (g.pane ? frame.speckles : frame.mirror_spots) += spot.drawn ? 1 : 0;
  }
  // The physical sensor model's frame (ToFSensorModel): depth, amplitude and the spots' truth.
  std::vector<DrawnSpot> render_physical(const Pose& pose, const std::vector<PixelReturn>& returns,
                                                     const std::vector<MultipathPatch>& patches, const cv::Mat& first_glass,
                                                     const cv::Mat& first_solid, std::mt19937_64& random,
                                                     SimulatedFrame& frame) const;
  // The illuminator's spot on every pane and mirror facing the camera (docs/simulator.md).
  std::vector<DrawnSpot> draw_specular_spots(const Pose& pose, const cv::Mat& first_glass, const cv::Mat& glass_depth,
                                             const cv::Mat& first_solid, const cv::Mat& solid_depth,
                                             std::mt19937_64& random, cv::Mat& clean, SimulatedFrame& frame) const;
  FrameTruth frame_truth(int index, const Pose& pose, const cv::Mat& first_glass, const cv::Mat& gt_mask,
                         const std::vector<DrawnSpot>& spots) const;

  Scenario scenario_;
  SceneGeometry geometry_;
  CameraIntrinsics intrinsics_;
};

}  // namespace glassfuse::sim
