#pragma once
// Stage 2: speckles are only searched in a region of interest centred on the image (paper).
#include <opencv2/core.hpp>

namespace glassfuse {

// Not given in the paper. 400x300 of 640x480 admits speckles up to about +-18 deg horizontally and
// +-14 deg vertically off the optical axis, beyond the paper's steepest (15 deg) pane.
struct RoiParams {
  int width = 400;
  int height = 300;
};

// The centred ROI, clipped to the image.
cv::Rect centred_roi(cv::Size image, const RoiParams& params);

}  // namespace glassfuse
