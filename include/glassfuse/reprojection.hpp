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
  // Returns the filled region encloses on the pane's plane or at the speckle's range (its halo)
  // are glass too (docs/pipeline.md, "8. Fill"); false: only empty pixels are filled (the paper).
  bool enclosed_returns = true;
  // ...and sparse: at most this share of its 5x5 neighbourhood returns (a halo's scattered returns
  // are sparse; a band, a sticker or an object on the pane is a solid surface and is not glass).
  double enclosed_max_fill = 0.5;
  // ...except within this many blob radii of the speckle's centre, where an enclosed return at the
  // speckle's own range is its halo however dense: a lens's scatter falls off with the distance
  // from the strong return, so next to it the halo is a solid ring. 0 = sparse everywhere.
  double halo_radius_factor = 4.0;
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
  float at(int u, int v) const;
  // at(u, v) for u in [u0, u1) into out[0 .. u1 - u0): one loop per mode without branches, so
  // that it vectorises.
  void span(int v, int u0, int u1, float* out) const;

 private:
  FillMode mode_;
  double xs_, ys_, depth_, gain_, max_depth_;
  double inv_fx_, inv_fy_, cx_, cy_;
};

inline float PaneDepth::at(int u, int v) const {
  float z;
  span(v, u, u + 1, &z);
  return z;
}

}  // namespace glassfuse
