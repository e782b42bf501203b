#pragma once
// Stage 8: the region holding a confirmed speckle is filled with the pane's depth.
#include <Eigen/Core>
#include <string_view>
#include <optional>

#include "glassfuse/depth_image.hpp"

namespace glassfuse {

enum class FillMode {
  kPaper,  // speckle depth plus a horizontal gradient ~ depth * horizontal offset (the paper)
  kPlane,  // exact ray-plane intersection with the pane whose normal is the speckle's ray
};
std::optional<FillMode> parse_fill_mode(std::string_view text);
std::string_view fill_mode_name(FillMode mode);

struct ReprojectionParams {
  FillMode mode = FillMode::kPlane;
  double gradient_gain = 1.0;  // kPaper only: 1 = the first-order slope of the plane model
  double max_depth_m = 10.0;   // pixels whose fill would lie farther are left empty
};

// The pane through the speckle's 3D point, perpendicular to the speckle's ray.
struct PanePlane {
  Eigen::Vector3d normal;  // unit, pointing back at the camera
  double offset = 0;       // normal . X = offset for points X on the pane
};

PanePlane pane_from_speckle(cv::Point2f pixel, double depth_m, const CameraIntrinsics& intrinsics);

// Depth along the optical axis at pixel (u, v) for a speckle at `speckle` with depth `depth_m`;
// 0 when the pixel's ray misses the pane or lands beyond max_depth_m.
class PaneDepth {
 public:
  PaneDepth(cv::Point2f speckle, double depth_m, const CameraIntrinsics& intrinsics, const ReprojectionParams& params);
  float at(int u, int v) const;  // inline below: called once per filled pixel
  // at(u, v) for u in [u0, u1) into out[0 .. u1 - u0): the same arithmetic, one loop per mode
  // without branches, so that it vectorises.
  void span(int v, int u0, int u1, float* out) const;

 private:
  FillMode mode_;
  double xs_, ys_, depth_, gain_, max_depth_;
  double inv_fx_, inv_fy_, cx_, cy_;
};

inline float PaneDepth::at(int u, int v) const {
  const double x = (u - cx_) * inv_fx_;
  double z;
  if (mode_ == FillMode::kPlane) {
    // Pane: ray_s . X = depth * |ray_s|^2 with ray_s = (xs, ys, 1); pixel ray X = z (x, y, 1).
    const double y = (v - cy_) * inv_fy_;
    const double denominator = xs_ * x + ys_ * y + 1.0;
    if (denominator <= 1e-3) return 0.f;  // the ray runs parallel to or away from the pane
    z = depth_ * (xs_ * xs_ + ys_ * ys_ + 1.0) / denominator;
  } else {
    // The paper: speckle depth plus a horizontal gradient ~ depth * the speckle's horizontal
    // offset; gain 1 is the plane's first-order slope dz/du = -depth * xs / fx.
    z = depth_ * (1.0 - gain_ * xs_ * (x - xs_));
  }
  return (z > 0.0 && z <= max_depth_) ? static_cast<float>(z) : 0.f;
}

}  // namespace glassfuse
