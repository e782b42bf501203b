#include "glassfuse/occupancy/map_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace glassfuse::occupancy {

namespace {

// The figure's horizontal and vertical coordinate of a point (world axes: x right, y down, z forward).
cv::Point2d project(double x, double y, double z, FigureView view) {
  return view == FigureView::kTop ? cv::Point2d(x, z) : cv::Point2d(z, -y);
}
cv::Point2d project(const OccupiedCell& c, FigureView view) { return project(c.x, c.y, c.z, view); }

const cv::Scalar kGlass(230, 120, 20), kOpaque(120, 120, 120), kTrajectory(0, 0, 220), kInk(0, 0, 0),
    kGrid(225, 225, 225);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// A tick every 0.5, 1, 2 or 5 m: at least two, at most ~12 along the longer axis.
double tick_step(double span_m) {
  for (const double step : {0.5, 1.0, 2.0, 5.0, 10.0}) {
    if (span_m / step <= 12) return step;
  }
  return 20.0;
}

std::string metres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, std::fabs(v - std::round(v)) < 1e-9 ? "%.0f" : "%.1f", v);
  return text;
}

}  // namespace

cv::Mat render_figure(const std::vector<FigurePanel>& panels, FigureView view, double resolution_m, int pixels_per_cell,
                      const std::vector<Eigen::Vector3d>& trajectory) {
  pixels_per_cell = std::max(1, pixels_per_cell);
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x, max_x = -min_x, max_y = -min_x;
  const auto extend = [&](const cv::Point2d& p) {
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  };
  for (const auto& panel : panels) {
    for (const auto& c : panel.cells) extend(project(c, view));
  }
  for (const auto& p : trajectory) extend(project(p.x(), p.y(), p.z(), view));
  if (!std::isfinite(min_x)) min_x = min_y = 0, max_x = max_y = 1;  // no occupied cell anywhere
  // Room below the panels for the x tick labels, left of them for the y ones.
  constexpr int kMargin = 8, kTitle = 40, kLeft = 44, kBottom = 40;  // title, then the y axis name
  const int cols = static_cast<int>(std::lround((max_x - min_x) / resolution_m)) + 1,
            rows = static_cast<int>(std::lround((max_y - min_y) / resolution_m)) + 1;
  // A huge map is drawn at one pixel per cell rather than refused.
  if (static_cast<int64_t>(cols) * rows * pixels_per_cell * pixels_per_cell > 16'000'000) pixels_per_cell = 1;
  const int plot_w = cols * pixels_per_cell, plot_h = rows * pixels_per_cell;
  const int panel_w = plot_w + kLeft + 2 * kMargin, panel_h = plot_h + kTitle + kMargin + kBottom;
  const int width = std::max(panel_w * static_cast<int>(std::max<size_t>(1, panels.size())), 760);  // the legend and its 1 m bar fit
  cv::Mat figure(panel_h + kMapLegendHeight, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const double px_per_m = pixels_per_cell / resolution_m;
  const double step = tick_step(std::max(max_x - min_x, max_y - min_y));
  const char* x_name = view == FigureView::kTop ? "x (m)" : "z, forward (m)";
  const char* y_name = view == FigureView::kTop ? "z, forward (m)" : "height, -y (m)";
  for (size_t i = 0; i < panels.size(); ++i) {
    const int x0 = static_cast<int>(i) * panel_w + kLeft + kMargin, y0 = kTitle;
    // Where a world coordinate lands (the centre of its cell).
    const auto to_pixel = [&](const cv::Point2d& p) {
      return cv::Point(x0 + static_cast<int>(std::lround((p.x - min_x) * px_per_m)) + pixels_per_cell / 2,
                       y0 + plot_h - 1 - static_cast<int>(std::lround((p.y - min_y) * px_per_m)) - pixels_per_cell / 2);
    };
    // Grid lines and tick labels in metres.
    for (double v = std::ceil(min_x / step) * step; v <= max_x + 1e-9; v += step) {
      const int x = to_pixel({v, min_y}).x;
      cv::line(figure, {x, y0}, {x, y0 + plot_h}, kGrid);
      cv::line(figure, {x, y0 + plot_h}, {x, y0 + plot_h + 4}, kInk);
      cv::putText(figure, metres(v), {x - 8, y0 + plot_h + 17}, kFont, 0.4, kInk, 1, cv::LINE_AA);
    }
    for (double v = std::ceil(min_y / step) * step; v <= max_y + 1e-9; v += step) {
      const int y = to_pixel({min_x, v}).y;
      cv::line(figure, {x0, y}, {x0 + plot_w, y}, kGrid);
      cv::line(figure, {x0 - 4, y}, {x0, y}, kInk);
      cv::putText(figure, metres(v), {x0 - kLeft + 4, y + 4}, kFont, 0.4, kInk, 1, cv::LINE_AA);
    }
    cv::putText(figure, x_name, {x0 + plot_w / 2 - 30, y0 + plot_h + 34}, kFont, 0.45, kInk, 1, cv::LINE_AA);
    cv::putText(figure, y_name, {x0 - kLeft + 2, y0 - 6}, kFont, 0.4, kInk, 1, cv::LINE_AA);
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
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        cv::Scalar colour;
        if (glass.at<int>(r, c) > 0) {
          colour = kGlass;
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
    cv::rectangle(figure, cv::Rect(x0 - 1, y0 - 1, plot_w + 2, plot_h + 2), kInk);  // around the cells, not over them
    // The camera's path, from a circle at its start.
    if (!trajectory.empty()) {
      std::vector<cv::Point> path;
      for (const auto& p : trajectory) path.push_back(to_pixel(project(p.x(), p.y(), p.z(), view)));
      cv::polylines(figure, path, false, kTrajectory, 2, cv::LINE_AA);
      cv::circle(figure, path.front(), 4, kTrajectory, cv::FILLED);
    }
    cv::putText(figure, panels[i].title, cv::Point(x0, 17), kFont, 0.55, kInk, 1, cv::LINE_AA);
    if (i > 0) cv::line(figure, {x0 - kLeft - kMargin, 0}, {x0 - kLeft - kMargin, panel_h - 1}, cv::Scalar(180, 180, 180));
  }
  // The legend: one swatch per colour the panels use.
  const int ly = panel_h + 6;
  int lx = kMargin;
  const auto entry = [&](const cv::Scalar& colour, const std::string& label, bool line) {
    if (line) {
      cv::line(figure, {lx, ly + 7}, {lx + 16, ly + 7}, colour, 2);
    } else {
      cv::rectangle(figure, cv::Rect(lx, ly, 14, 14), colour, cv::FILLED);
    }
    cv::putText(figure, label, {lx + 20, ly + 12}, kFont, 0.45, kInk, 1, cv::LINE_AA);
    int baseline = 0;
    lx += 20 + cv::getTextSize(label, kFont, 0.45, 1, &baseline).width + 16;
  };
  entry(kGlass, "glass", false);
  entry(kOpaque, "opaque (darker: more cells stacked)", false);
  if (!trajectory.empty()) entry(kTrajectory, "camera path (dot: start)", true);
  // The scale bar, one for all panels (they share the scale): 1 m, or half a tick step if 1 m is
  // wider than what is left of the legend's line.
  const double bar_m = px_per_m <= width - lx - 60 ? 1.0 : step / 2;
  const int bar_px = static_cast<int>(std::lround(bar_m * px_per_m));
  cv::rectangle(figure, cv::Rect(lx, ly + 6, bar_px, 3), kInk, cv::FILLED);  // exactly bar_m long
  cv::line(figure, {lx, ly + 2}, {lx, ly + 12}, kInk, 1);
  cv::line(figure, {lx + bar_px - 1, ly + 2}, {lx + bar_px - 1, ly + 12}, kInk, 1);
  cv::putText(figure, metres(bar_m) + " m", {lx + bar_px + 6, ly + 12}, kFont, 0.45, kInk, 1, cv::LINE_AA);
  return figure;
}

}  // namespace glassfuse::occupancy
