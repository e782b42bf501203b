#include "glassfuse/outer_contours.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace glassfuse {

namespace {

// Freeman directions as OpenCV numbers them: 0 right, 1 up-right, 2 up, ... 7 down-right.
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, -1, -1, -1, 0, 1, 1, 1};

}  // namespace

void OuterContours::find(const cv::Mat& binary) {
  label_blobs(binary);
  trace_outer();
}

void OuterContours::find(const RowBits& padded) {
  label_blobs(padded);
  trace_outer();
}

void OuterContours::label_blobs(const cv::Mat& binary) {
  CV_Assert(binary.type() == CV_8UC1);
  own_bits_.set_padded(binary);  // both labellings and the trace read the patch from its bits
  padded_ = nullptr;
  blobs_.label(bits(), true, RunLabels::Connectivity::kEight);
}

void OuterContours::label_blobs(const RowBits& padded) {
  padded_ = &padded;
  blobs_.label(bits(), true, RunLabels::Connectivity::kEight);
}

cv::Rect OuterContours::blob_box(int blob) const {
  int x0 = std::numeric_limits<int>::max(), y0 = x0, x1 = -1, y1 = -1;
  // Its first run is its top row's (raster order): the runs before it are not its.
  const std::vector<RunLabels::Run>& runs = blobs_.runs();
  for (size_t r = static_cast<size_t>(blobs_.first_run(blob)); r < runs.size(); ++r) {
    if (runs[r].label != blob) continue;
    x0 = std::min(x0, runs[r].x0);
    x1 = std::max(x1, runs[r].x1);
    y0 = std::min(y0, runs[r].y);
    y1 = std::max(y1, runs[r].y);
  }
  return {x0 - 1, y0 - 1, x1 - x0, y1 - y0 + 1};  // padded coordinates to the patch's
}

void OuterContours::trace_outer() {
  background_.label(bits(), false, RunLabels::Connectivity::kFour);
  blob_owner_.assign(static_cast<size_t>(blobs_.count()) + 1, -1);
  background_owner_.assign(static_cast<size_t>(background_.count()) + 1, -1);
  contour_blob_.clear();
  contour_begin_.assign(1, 0);
  points_.clear();
  for (int blob = 1; blob <= blobs_.count(); ++blob) {
    if (owner_of_blob(blob) != blob) continue;  // inside another blob's hole: not an outer contour
    const RunLabels::Run& first = blobs_.runs()[static_cast<size_t>(blobs_.first_run(blob))];
    contour_blob_.push_back(blob);
    trace(first.x0, first.y);
    contour_begin_.push_back(static_cast<int>(points_.size()));
  }
}

// A blob's first pixel (raster order) has the background around the blob on its left, and a
// hole's first pixel has the blob around the hole above it; the padding's part (label 1) is the
// outside. So the nesting is read off the labels without tracing any hole.
int OuterContours::owner_of_blob(int blob) const {
  int& memo = blob_owner_[static_cast<size_t>(blob)];
  if (memo < 0) {
    const RunLabels::Run& first = blobs_.runs()[static_cast<size_t>(blobs_.first_run(blob))];
    const int around = background_.label_at(first.x0 - 1, first.y);
    memo = around == 1 ? blob : owner_of_background(around);
  }
  return memo;
}

int OuterContours::owner_of_background(int part) const {
  if (part == 1) return 0;
  int& memo = background_owner_[static_cast<size_t>(part)];
  if (memo < 0) {
    const RunLabels::Run& first = background_.runs()[static_cast<size_t>(background_.first_run(part))];
    memo = owner_of_blob(blobs_.label_at(first.x0, first.y - 1));
  }
  return memo;
}

// Suzuki and Abe's outer border following, in OpenCV's order (icvFetchContour): from the start
// pixel, whose left neighbour is empty, search clockwise for the first neighbour; then at each
// pixel search counterclockwise from the one after the pixel it was entered from. Stop on coming
// back to the start pixel about to step to that first neighbour again.
void OuterContours::trace(int x0, int y0) {
  const RowBits& bits = this->bits();
  auto set = [&](int x, int y) { return bits.test(x, y); };
  int s = 4;
  do {
    s = (s - 1) & 7;
  } while (!set(x0 + kDx[s], y0 + kDy[s]) && s != 4);
  if (s == 4) {  // a single pixel
    points_.emplace_back(x0 - 1, y0 - 1);
    return;
  }
  const int x1 = x0 + kDx[s], y1 = y0 + kDy[s];
  int x3 = x0, y3 = y0;
  for (;;) {
    int x4 = x3, y4 = y3;
    for (int k = 1; k <= 8; ++k) {  // counterclockwise from s + 1; the last tried is s itself
      const int d = (s + k) & 7;
      if (set(x3 + kDx[d], y3 + kDy[d])) {
        s = d;
        x4 = x3 + kDx[d];
        y4 = y3 + kDy[d];
        break;
      }
    }
    points_.emplace_back(x3 - 1, y3 - 1);
    if (x4 == x0 && y4 == y0 && x3 == x1 && y3 == y1) return;
    x3 = x4;
    y3 = y4;
    s = (s + 4) & 7;
  }
}

// As cv::pointPolygonTest(contour, point, true): the distance to the nearest edge, the sign from
// the count of edge crossings of a ray to the right.
double OuterContours::signed_distance(int contour, cv::Point2f point) const {
  const cv::Point* first = begin(contour);
  const cv::Point* last = end(contour);
  const double px = point.x, py = point.y;
  double min_num = std::numeric_limits<double>::max(), min_denom = 1;
  int crossings = 0;
  cv::Point v = *(last - 1);
  for (const cv::Point* it = first; it != last; ++it) {
    const cv::Point v0 = v;
    v = *it;
    const double dx = v.x - v0.x, dy = v.y - v0.y;
    const double dx1 = px - v0.x, dy1 = py - v0.y, dx2 = px - v.x, dy2 = py - v.y;
    double num, denom = 1;
    if (dx1 * dx + dy1 * dy <= 0) {
      num = dx1 * dx1 + dy1 * dy1;
    } else if (dx2 * dx + dy2 * dy >= 0) {
      num = dx2 * dx2 + dy2 * dy2;
    } else {
      num = dy1 * dx - dx1 * dy;
      num *= num;
      denom = dx * dx + dy * dy;
    }
    if (num * min_denom < min_num * denom) {
      min_num = num;
      min_denom = denom;
      if (min_num == 0) break;
    }
    if ((v0.y <= py && v.y <= py) || (v0.y > py && v.y > py) || (v0.x < px && v.x < px)) continue;
    double side = dy1 * dx - dx1 * dy;
    if (dy < 0) side = -side;
    crossings += side > 0 ? 1 : 0;
  }
  const double distance = std::sqrt(min_num / min_denom);
  return crossings % 2 == 0 ? -distance : distance;
}

template <class EdgeFn>
void OuterContours::for_each_edge(int contour, EdgeFn&& edge) const {
  cv::Point previous = *(end(contour) - 1);  // closed: the last point joins the first
  for (const cv::Point* it = begin(contour); it != end(contour); ++it) {
    edge(previous, *it);
    previous = *it;
  }
}

double OuterContours::perimeter(int contour) const {
  double length = 0;
  for_each_edge(contour, [&](cv::Point a, cv::Point b) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    length += std::sqrt(dx * dx + dy * dy);
  });
  return length;
}

double OuterContours::area(int contour) const {
  double twice = 0;  // the shoelace sum
  for_each_edge(contour, [&](cv::Point a, cv::Point b) {
    twice += static_cast<double>(a.x) * b.y - static_cast<double>(a.y) * b.x;
  });
  return std::abs(twice) * 0.5;
}

cv::Rect OuterContours::bounding_box(int contour) const {
  int x0 = std::numeric_limits<int>::max(), y0 = x0, x1 = -1, y1 = -1;
  for (const cv::Point* it = begin(contour); it != end(contour); ++it) {
    x0 = std::min(x0, it->x);
    y0 = std::min(y0, it->y);
    x1 = std::max(x1, it->x);
    y1 = std::max(y1, it->y);
  }
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

const cv::Mat& OuterContours::fill(int contour) {
  const int owner = contour_blob_[static_cast<size_t>(contour)];
  filled_ = filled_buffer_.view({bits().cols() - 2, bits().rows() - 2}, CV_8UC1);
  set_zero(filled_);
  auto paint = [&](const RunLabels::Run& run) {
    uint8_t* row = filled_.ptr<uint8_t>(run.y - 1);
    std::fill(row + run.x0 - 1, row + run.x1 - 1, 255);
  };
  for (const RunLabels::Run& run : blobs_.runs()) {
    if (owner_of_blob(run.label) == owner) paint(run);
  }
  for (const RunLabels::Run& run : background_.runs()) {
    if (owner_of_background(run.label) == owner) paint(run);
  }
  return filled_;
}

}  // namespace glassfuse
