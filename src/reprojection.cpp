#include "glassfuse/reprojection.hpp"

#include <cmath>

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


}  // namespace glassfuse
