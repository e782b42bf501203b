#include "glassfuse/cored_speckle.hpp"

#include <algorithm>
#include <cmath>

namespace glassfuse {

namespace {
constexpr double kFringeFill = 0.25;  // a ring of the fringe holds at least this share of returns
}  // namespace

CoredDisk CoredDiskMeasure::measure(const cv::Mat& metric, const cv::Mat& core, cv::Point2f centre, float depth_m,
                                    float band_m, int max_radius_px, double min_ring_fill) {
  CoredDisk disk;
  disk.centre = centre;
  if (max_radius_px < 1) return disk;
  const size_t rings = static_cast<size_t>(max_radius_px) + 1;
  ring_total_.assign(rings, 0);
  ring_filled_.assign(rings, 0);
  const int cx = cvRound(centre.x), cy = cvRound(centre.y);
  const int y0 = std::max(0, cy - max_radius_px), y1 = std::min(metric.rows - 1, cy + max_radius_px);
  const int x0 = std::max(0, cx - max_radius_px), x1 = std::min(metric.cols - 1, cx + max_radius_px);
  const int limit2 = (max_radius_px + 1) * (max_radius_px + 1) - 1;  // the last ring whole
  for (int y = y0; y <= y1; ++y) {
    const float* m = metric.ptr<float>(y);
    const uint8_t* c = core.ptr<uint8_t>(y);
    const int dy2 = (y - cy) * (y - cy);
    for (int x = x0; x <= x1; ++x) {
      const int d2 = (x - cx) * (x - cx) + dy2;
      if (d2 > limit2) continue;
      const size_t ring = static_cast<size_t>(std::sqrt(static_cast<float>(d2)));
      ++ring_total_[ring];
      ring_filled_[ring] += (c[x] != 0) | ((m[x] > 0.f) & (std::abs(m[x] - depth_m) <= band_m));
    }
  }
  // Rings cut by the image's side count what lies inside it: a speckle there is clipped, not open.
  int radius = 0;
  long inside = 0, filled = 0;
  bool edge_seen = false;
  for (size_t r = 0; r < rings; ++r) {
    if (ring_total_[r] == 0) continue;
    if (r > 0 && ring_filled_[r] < min_ring_fill * ring_total_[r]) {
      edge_seen = true;
      break;
    }
    inside += ring_total_[r];
    filled += ring_filled_[r];
    radius = static_cast<int>(r);
  }
  if (radius < 1) return disk;
  disk.found = true;
  disk.radius_px = radius + 0.5;
  disk.fill = inside > 0 ? static_cast<double>(filled) / static_cast<double>(inside) : 0.0;
  disk.reaches_limit = !edge_seen;  // it went on to the search radius, or to the image's farthest pixel
  const cv::Rect image(0, 0, metric.cols, metric.rows);
  disk.bbox = cv::Rect(cx - radius, cy - radius, 2 * radius + 1, 2 * radius + 1) & image;
  const int fringe_limit = std::min(max_radius_px, static_cast<int>(std::lround(1.5 * radius)));
  int fringe = radius;
  for (int r = radius + 1; r <= fringe_limit; ++r) {
    const size_t ring = static_cast<size_t>(r);
    if (ring_total_[ring] > 0 && ring_filled_[ring] < kFringeFill * ring_total_[ring]) break;
    fringe = r;
  }
  disk.fringe_radius_px = fringe + 0.5;
  disk.fringe_bbox = cv::Rect(cx - fringe, cy - fringe, 2 * fringe + 1, 2 * fringe + 1) & image;
  return disk;
}

}  // namespace glassfuse
