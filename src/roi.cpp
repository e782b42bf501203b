#include "glassfuse/roi.hpp"

#include <algorithm>
#include <cmath>

namespace glassfuse {

cv::Rect centred_roi(cv::Size image, const RoiParams& params) {
  const int width = std::min(params.width, image.width);
  const int height = std::min(params.height, image.height);
  return {(image.width - width) / 2, (image.height - height) / 2, width, height};
}

cv::Rect speckle_roi(cv::Size image, const CameraIntrinsics& k, const RoiParams& params) {
  cv::Rect roi = centred_roi(image, params);
  if (params.mount_pitch_deg == 0.0) return roi;
  // The row a vertical pane's speckle lies on, from the principal point (not the image's centre).
  const double row = k.cy - k.fy * std::tan(params.mount_pitch_deg * M_PI / 180.0);
  roi.y = std::clamp(static_cast<int>(std::lround(row - 0.5 * (roi.height - 1))), 0, image.height - roi.height);
  return roi;
}

}  // namespace glassfuse
