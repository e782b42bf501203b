#pragma once
// Morphological closing (dilate, then erode) of a binary patch by an ellipse, as
// cv::morphologyEx(MORPH_CLOSE, getStructuringElement(MORPH_ELLIPSE, 2r+1), BORDER_CONSTANT, 0)
// computes it: pixels outside the patch count as empty in both steps. Our own so that no call
// allocates once the buffers have grown (OpenCV builds a filter engine on every call).
#include <cstdint>
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/mat_buffer.hpp"
#include "glassfuse/run_labels.hpp"

namespace glassfuse {

class BinaryClosing {
 public:
  // `in` CV_8UC1 (non-zero = set). Returns the closing, CV_8UC1 with 255 = set, valid until the
  // next call. radius 0 returns a copy.
  const cv::Mat& apply(const cv::Mat& in, int radius);
  // The same closing as bits inside a one-pixel empty border (RowBits::set_padded's layout), the
  // outer contours' input, valid until the next call: only the box the closing can change is
  // converted (the rest is clear), with no byte image of the whole patch in between.
  const RowBits& apply_padded(const cv::Mat& in, int radius);

 private:
  void set_radius(int radius);
  // Writes the dilation (erode false) or erosion of the contiguous w x h image `in` into `out`.
  void filter(const uint8_t* in, int w, int h, bool erode, uint8_t* out);
  // The closing of the set pixels' box into eroded_ (box.width x box.height, rows back to back);
  // false if nothing is set.
  bool close_box(const cv::Mat& in, int radius, cv::Rect& box);
  int radius_ = -1;
  std::vector<int> half_width_;  // per kernel row (dy = row - radius), the span's half width
  // Contiguous w x h buffers (rows back to back), grown, never shrunk: per half width s the
  // image filtered along x by [-s, s]; the box's input, its dilation and its erosion.
  std::vector<std::vector<uint8_t>> rows_;
  std::vector<uint8_t> input_, dilated_, eroded_;
  MatBuffer closed_buffer_;
  cv::Mat closed_;
  RowBits closed_bits_;
};

}  // namespace glassfuse
