#pragma once
// Stage 5: a glass speckle floats in empty space. Eight rectangles around its bounding box are
// summed on an integral image of the binarised depth (paper, Empty Space Verification).
#include <opencv2/core.hpp>

namespace glassfuse {

struct EmptySpaceParams {
  double threshold = 0.3;  // filled ratio must be below this; preset 3: 0.3, preset 2: 0.07
  double cell_scale = 1.0; // each rectangle is the bbox size times this
  int gap_px = 2;          // rectangles start this far from the bbox (mixed pixels at its rim)
};

class EmptySpaceCheck {
 public:
  explicit EmptySpaceCheck(const EmptySpaceParams& params = {}) : params_(params) {}

  // Builds the integral image of `valid` (CV_8UC1, 0/1). Once per frame.
  void prepare(const cv::Mat& valid);
  // Filled pixels / total pixels over the 8 rectangles, clipped to the image; 1 if none fit.
  double filled_ratio(const cv::Rect& bbox) const;
  bool passes(double ratio) const { return ratio < params_.threshold; }
  // Filled pixels / total pixels of one rectangle, clipped to the image; 1 if it lies outside.
  double fill_of(const cv::Rect& rect) const;

 private:
  long long sum(const cv::Rect& r) const;
  EmptySpaceParams params_;
  cv::Mat integral_;  // CV_32SC1, (rows+1) x (cols+1)
};

}  // namespace glassfuse
