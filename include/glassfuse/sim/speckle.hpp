#pragma once
// The physical speckle model (docs/simulator.md, "The speckle"): the camera sees its own illuminator
// mirrored in a specular surface, i.e. a source at distance 2d, as a glare halo whose intensity falls
// as 1/(2d)^2. Where the halo exceeds the full well the pixels saturate (invalid); where it falls to
// the validity threshold they thin out in dropouts.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <random>

#include "glassfuse/sim/scenario.hpp"

namespace glassfuse::sim {

struct SpeckleShape {
  double radius_px = 0;  // outer radius of the valid spot (halo at the validity threshold)
  double core_px = 0;    // saturated, invalid core; 0 while the peak is below the full well
};

// Nominal radii (no jitter, no rim irregularity) at perpendicular distance `distance_m` from the
// surface, with the spot `off_axis_rad` off the optical axis, for a surface of `reflectance`.
SpeckleShape speckle_shape(const SpeckleModel& model, double distance_m, double off_axis_rad, double reflectance);

// Where the camera at `camera` sees the mirror image of the illuminator at `illuminator` in the
// plane through `plane_point` with unit normal `normal`: the specular point on the plane.
Eigen::Vector3d mirror_point(const Eigen::Vector3d& camera, const Eigen::Vector3d& illuminator,
                             const Eigen::Vector3d& plane_point, const Eigen::Vector3d& normal);

struct SpotPixels {
  int valid = 0;      // pixels given the surface's depth
  int saturated = 0;  // pixels of the core, set invalid
};

// Draws one spot centred at pixel (u, v) into `clean` (CV_64FC1 metres, 0 = no return): only on
// pixels whose `owner` (CV_32SC1) is `object`, at that pixel's `surface_depth` (CV_64FC1). Applies
// the per-frame radius jitter, the rim irregularity and the SNR dropouts from `random`.
SpotPixels draw_spot(const SpeckleModel& model, SpeckleShape shape, double u, double v, const cv::Mat& owner, int object,
                     const cv::Mat& surface_depth, cv::Mat& clean, std::mt19937_64& random);

}  // namespace glassfuse::sim
