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
  // With the amplitude image: a return next to the fill, on the pane's plane, whose amplitude is
  // below this share of the brightest return of its surface within 3 px is a mixed pixel mostly
  // of glass: the lens's core blur spilled its neighbour's light into it, and a pixel gets less
  // than half a surface's light when less than half of its footprint is that surface. Up to 2 px
  // out from the fill (the core blur's reach). 0 = off.
  double edge_spill_ratio = 0.5;
  // With the amplitude image: an enclosed return below this share of the amplitude of the returns
  // that bound the fill (the pane's frame, median) is stray light, not a surface, whatever its
  // depth or density: a surface before the pane, lit by the same illuminator from nearer, returns
  // at least its albedo's share of the frame's light, and the lens's scatter carries a few per cent
  // of a return into its surroundings, mixed there with the rest of the scene's glare, which pulls
  // the depth nearer. Glass in the mask; the fused depth keeps a return nearer than the pane (the
  // fill never moves a return away from the camera: a surface darker than a tenth of the frame
  // would otherwise be hidden). 0 = off.
  double scatter_amplitude_ratio = 0.1;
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
