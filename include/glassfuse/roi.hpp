#pragma once
// Stage 2: speckles are only searched in a region of interest centred on the image (paper), or
// where a vertical pane's speckle lies when the camera is mounted pitched.
#include <opencv2/core.hpp>

#include "glassfuse/depth_image.hpp"

namespace glassfuse {

// Not given in the paper. 400x300 of 640x480 admits speckles up to about +-18 deg horizontally and
// +-14 deg vertically off the optical axis, beyond the paper's steepest (15 deg) pane.
struct RoiParams {
  int width = 400;
  int height = 300;
  // The camera's mount pitch, deg, positive nose down. The speckle lies where the pane's normal
  // points, so a camera mounted 15 deg down sees a wall's speckles fy tan 15 deg (159 px at VGA)
  // above the image's centre, outside a centred 300 px ROI: the ROI is centred there instead.
  double mount_pitch_deg = 0.0;
};

// The ROI (centred, or moved up by the mount pitch), moved and clipped to lie inside the image.
cv::Rect speckle_roi(cv::Size image, const CameraIntrinsics& k, const RoiParams& params);
// The centred ROI of a camera mounted level.
cv::Rect centred_roi(cv::Size image, const RoiParams& params);

}  // namespace glassfuse
