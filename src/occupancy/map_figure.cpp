#include "glassfuse/occupancy/map_figure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace glassfuse::occupancy {

namespace {

// The figure's horizontal and vertical coordinate of a cell (world axes: x right, y down, z forward).
cv::Point2d project(const OccupiedCell& c, FigureView view) {
  return view == FigureView::kTop ? cv::Point2d(c.x, c.z) : cv::Point2d(c.z, -c.y);
}

}  // namespace

cv::Mat render_figure(const std::vector<FigurePanel>& panels, FigureView view, double resolution_m, int pixels_per_cell) {
  pixels_per_cell = std::max(1, pixels_per_cell);
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x, max_x = -min_x, max_y = -min_x;
  for (const auto& panel : panels) {
    for (const auto& c : panel.cells) {
      const cv::Point2d p = project(c, view);
      min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    }
  }
  if (!std::isfinite(min_x)) min_x = min_y = 0, max_x = max_y = 1;  // no occupied cell anywhere
  constexpr int kMargin = 8, kTitle = 24;
  const int cols = static_cast<int>(std::lround((max_x - min_x) / resolution_m)) + 1,
            rows = static_cast<int>(std::lround((max_y - min_y) / resolution_m)) + 1;
  // A huge map is drawn at one pixel per cell rather than refused.
  if (static_cast<int64_t>(cols) * rows * pixels_per_cell * pixels_per_cell > 16'000'000) pixels_per_cell = 1;
  const int panel_w = cols * pixels_per_cell + 2 * kMargin, panel_h = rows * pixels_per_cell + 2 * kMargin + kTitle;
  cv::Mat figure(panel_h, panel_w * static_cast<int>(std::max<size_t>(1, panels.size())), CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < panels.size(); ++i) {
    // Per column of the view: how many opaque and glass cells stack behind it.
    cv::Mat opaque = cv::Mat::zeros(rows, cols, CV_32SC1), glass = cv::Mat::zeros(rows, cols, CV_32SC1);
    for (const auto& c : panels[i].cells) {
      const cv::Point2d p = project(c, view);
      const int col = static_cast<int>(std::lround((p.x - min_x) / resolution_m));
      const int row = rows - 1 - static_cast<int>(std::lround((p.y - min_y) / resolution_m));
      ++(c.glass ? glass : opaque).at<int>(row, col);
    }
    double most = 1;
    cv::minMaxLoc(opaque, nullptr, &most);
    const int x0 = static_cast<int>(i) * panel_w + kMargin, y0 = kTitle + kMargin;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        cv::Scalar colour;
        if (glass.at<int>(r, c) > 0) {
          colour = cv::Scalar(230, 120, 20);  // BGR: blue
        } else if (const int n = opaque.at<int>(r, c); n > 0) {
          const double shade = 200.0 - 160.0 * n / std::max(1.0, most);
          colour = cv::Scalar(shade, shade, shade);
        } else {
          continue;
        }
        cv::rectangle(figure, cv::Rect(x0 + c * pixels_per_cell, y0 + r * pixels_per_cell, pixels_per_cell, pixels_per_cell),
                      colour, cv::FILLED);
      }
    }
    cv::putText(figure, panels[i].title, cv::Point(x0, kTitle - 6), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    if (i > 0) cv::line(figure, {x0 - kMargin, 0}, {x0 - kMargin, panel_h - 1}, cv::Scalar(180, 180, 180));
  }
  return figure;
}

}  // namespace glassfuse::occupancy
