#pragma once
// Scratch images whose size changes from call to call (a candidate's patch) without allocating:
// cv::Mat::create reallocates on every change of size, and cv::Mat::setTo allocates a block
// buffer on every call (OpenCV 4.6). A MatBuffer keeps the largest image asked for and hands out
// views of its top-left corner.
#include <algorithm>
#include <cstring>
#include <opencv2/core.hpp>

namespace glassfuse {

class MatBuffer {
 public:
  // A view of `size` and `type`; its contents are whatever the last user left there.
  cv::Mat view(cv::Size size, int type) {
    if (backing_.type() != type || backing_.rows < size.height || backing_.cols < size.width) {
      backing_.create(std::max(size.height, backing_.rows), std::max(size.width, backing_.cols), type);
    }
    return backing_(cv::Rect(0, 0, size.width, size.height));
  }

 private:
  cv::Mat backing_;
};

// Zeroes every pixel of `image` row by row: no allocation, unlike cv::Mat::setTo.
inline void set_zero(cv::Mat& image) {
  const size_t row_bytes = static_cast<size_t>(image.cols) * image.elemSize();
  for (int y = 0; y < image.rows; ++y) std::memset(image.ptr(y), 0, row_bytes);
}

}  // namespace glassfuse
