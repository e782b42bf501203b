#include "glassfuse/empty_space.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace glassfuse {

void EmptySpaceCheck::prepare(const cv::Mat& valid) {
  CV_Assert(valid.type() == CV_8UC1);
  cv::integral(valid, integral_, CV_32S);
}

long long EmptySpaceCheck::sum(const cv::Rect& r) const {
  const int x0 = r.x, y0 = r.y, x1 = r.x + r.width, y1 = r.y + r.height;
  return static_cast<long long>(integral_.at<int>(y1, x1)) - integral_.at<int>(y0, x1) - integral_.at<int>(y1, x0) +
         integral_.at<int>(y0, x0);
}

double EmptySpaceCheck::fill_of(const cv::Rect& rect) const {
  const cv::Rect clipped = rect & cv::Rect(0, 0, integral_.cols - 1, integral_.rows - 1);
  return clipped.area() > 0 ? static_cast<double>(sum(clipped)) / clipped.area() : 1.0;
}

double EmptySpaceCheck::filled_ratio(const cv::Rect& bbox) const {
  const cv::Rect image(0, 0, integral_.cols - 1, integral_.rows - 1);
  const int w = std::max(1, static_cast<int>(std::lround(bbox.width * params_.cell_scale)));
  const int h = std::max(1, static_cast<int>(std::lround(bbox.height * params_.cell_scale)));
  const int g = params_.gap_px;
  // Columns and rows of the 3x3 grid around the bbox; the centre cell is the speckle itself.
  const int xs[3] = {bbox.x - g - w, bbox.x, bbox.br().x + g};
  const int ws[3] = {w, bbox.width, w};
  const int ys[3] = {bbox.y - g - h, bbox.y, bbox.br().y + g};
  const int hs[3] = {h, bbox.height, h};
  long long filled = 0, total = 0;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      if (row == 1 && col == 1) continue;
      const cv::Rect cell = cv::Rect(xs[col], ys[row], ws[col], hs[row]) & image;
      if (cell.empty()) continue;
      filled += sum(cell);
      total += cell.area();
    }
  }
  return total > 0 ? static_cast<double>(filled) / static_cast<double>(total) : 1.0;
}

}  // namespace glassfuse
