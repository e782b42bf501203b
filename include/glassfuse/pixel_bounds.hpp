#pragma once
// The bounding box of the pixels a fill touched, grown pixel by pixel or a row's span at a time.
#include <algorithm>
#include <opencv2/core/types.hpp>

namespace glassfuse {

class PixelBounds {
 public:
  void add(int x, int y) { add_span(y, x, x); }
  // Pixels first..last (inclusive) of row y.
  void add_span(int y, int first, int last) {
    x0_ = std::min(x0_, first);
    x1_ = std::max(x1_, last);
    y0_ = std::min(y0_, y);
    y1_ = std::max(y1_, y);
  }
  void add(const cv::Rect& box) {
    if (box.area() <= 0) return;
    add_span(box.y, box.x, box.br().x - 1);
    add_span(box.br().y - 1, box.x, box.br().x - 1);
  }
  bool empty() const { return x1_ < x0_; }
  cv::Rect rect() const { return empty() ? cv::Rect() : cv::Rect(x0_, y0_, x1_ - x0_ + 1, y1_ - y0_ + 1); }
  cv::Point2f centre() const { return {0.5f * static_cast<float>(x0_ + x1_), 0.5f * static_cast<float>(y0_ + y1_)}; }

 private:
  int x0_ = 1 << 30, x1_ = -(1 << 30), y0_ = 1 << 30, y1_ = -(1 << 30);
};

}  // namespace glassfuse
