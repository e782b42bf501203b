#include "glassfuse/reprojection.hpp"

#include <cmath>

#include "glassfuse/simd_clones.hpp"

namespace glassfuse {

std::optional<FillMode> parse_fill_mode(std::string_view text) {
  if (text == "paper") return FillMode::kPaper;
  if (text == "plane") return FillMode::kPlane;
  return std::nullopt;
}

std::string_view fill_mode_name(FillMode mode) { return mode == FillMode::kPaper ? "paper" : "plane"; }

PanePlane pane_from_speckle(cv::Point2f pixel, double depth_m, const CameraIntrinsics& k) {
  const Eigen::Vector3d ray((pixel.x - k.cx) / k.fx, (pixel.y - k.cy) / k.fy, 1.0);
  const Eigen::Vector3d point = depth_m * ray;  // depth is along the optical axis
  PanePlane plane;
  plane.normal = -ray.normalized();  // a specular return comes back along the pane's normal
  plane.offset = plane.normal.dot(point);
  return plane;
}

PaneDepth::PaneDepth(cv::Point2f speckle, double depth_m, const CameraIntrinsics& k, const ReprojectionParams& params)
    : mode_(params.mode),
      xs_((speckle.x - k.cx) / k.fx),
      ys_((speckle.y - k.cy) / k.fy),
      depth_(depth_m),
      gain_(params.gradient_gain),
      max_depth_(params.max_depth_m),
      inv_fx_(1.0 / k.fx),
      inv_fy_(1.0 / k.fy),
      cx_(k.cx),
      cy_(k.cy) {}

namespace {

// The row loops, file-local so that their AVX2 clones link under clang too (it exports no plain
// symbol for a multiversioned function that other files call).

// Pane: ray_s . X = depth * |ray_s|^2 with ray_s = (xs, ys, 1); pixel ray X = z (x, y, 1).
// A denominator <= 1e-3: the ray runs parallel to or away from the pane, left empty.
GLASSFUSE_SIMD_CLONES void plane_row(double numerator, double xs, double ys, double y, int u0, int n, double cx,
                                     double inv_fx, double max_depth, float* __restrict out) {
  for (int i = 0; i < n; ++i) {
    const double x = (u0 + i - cx) * inv_fx;
    const double denominator = xs * x + ys * y + 1.0;
    const double z = numerator / denominator;
    out[i] = (denominator > 1e-3) & (z > 0.0) & (z <= max_depth) ? static_cast<float>(z) : 0.f;
  }
}

// The paper: speckle depth plus a horizontal gradient ~ depth * the speckle's horizontal offset;
// gain 1 is the plane's first-order slope dz/du = -depth * xs / fx.
GLASSFUSE_SIMD_CLONES void gradient_row(double depth, double gain, double xs, int u0, int n, double cx, double inv_fx,
                                        double max_depth, float* __restrict out) {
  for (int i = 0; i < n; ++i) {
    const double x = (u0 + i - cx) * inv_fx;
    const double z = depth * (1.0 - gain * xs * (x - xs));
    out[i] = (z > 0.0) & (z <= max_depth) ? static_cast<float>(z) : 0.f;
  }
}

}  // namespace

void PaneDepth::span(int v, int u0, int u1, float* out) const {
  const int n = u1 - u0;
  if (mode_ == FillMode::kPlane) {
    const double y = (v - cy_) * inv_fy_;
    const double numerator = depth_ * (xs_ * xs_ + ys_ * ys_ + 1.0);
    plane_row(numerator, xs_, ys_, y, u0, n, cx_, inv_fx_, max_depth_, out);
  } else {
    gradient_row(depth_, gain_, xs_, u0, n, cx_, inv_fx_, max_depth_, out);
  }
}

}  // namespace glassfuse
