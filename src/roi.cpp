#include "glassfuse/roi.hpp"

#include <algorithm>

namespace glassfuse {

cv::Rect centred_roi(cv::Size image, const RoiParams& params) {
  const int width = std::min(params.width, image.width);
  const int height = std::min(params.height, image.height);
  return {(image.width - width) / 2, (image.height - height) / 2, width, height};
}

}  // namespace glassfuse
