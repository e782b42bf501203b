#pragma once
// Morphological closing (dilate, then erode) of a binary patch by an ellipse, as
// cv::morphologyEx(MORPH_CLOSE, getStructuringElement(MORPH_ELLIPSE, 2r+1), BORDER_CONSTANT, 0)
// computes it: pixels outside the patch count as empty in both steps. Our own so that no call
// allocates once the buffers have grown (OpenCV builds a filter engine on every call).
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/mat_buffer.hpp"

namespace glassfuse {

class BinaryClosing {
 public:
  // `in` CV_8UC1 (non-zero = set). Returns the closing, CV_8UC1 with 255 = set, valid until the
  // next call. radius 0 returns a copy.
  const cv::Mat& apply(const cv::Mat& in, int radius);

 private:
  void set_radius(int radius);
  // Writes the dilation (erode false) or erosion of `in` into `out`.
  void filter(const cv::Mat& in, bool erode, MatBuffer& buffer, cv::Mat& out);
  int radius_ = -1;
  std::vector<int> half_width_;  // per kernel row (dy = row - radius), the span's half width
  std::vector<MatBuffer> row_buffers_;
  std::vector<cv::Mat> rows_;    // per half width w, the patch filtered along x by [-w, w]
  MatBuffer dilated_buffer_, box_buffer_, closed_buffer_;
  cv::Mat dilated_, closed_box_, closed_;
};

}  // namespace glassfuse
