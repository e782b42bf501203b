#pragma once
// Whether the 8-connected pixels of a binary patch that join a seed reach a side of a box, by a
// scanline flood (run by run) that stops as soon as they do: the circularity check's refusal of
// a blob that runs out of its patch, before any closing or labelling of the whole patch (a pane's
// frame or a pole gives many candidates, and each such blob reaches a side within a few runs).
#include <algorithm>
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/mat_buffer.hpp"
#include "glassfuse/run_labels.hpp"  // next_of_kind

namespace glassfuse {

class SpanFlood {
 public:
  struct Sides {
    bool left = false, top = false, right = false, bottom = false;
  };
  // The non-zero pixels inside `allowed` that are 8-connected to `seed` (a non-zero pixel inside
  // it) through such pixels: whether one of them lies on a side of `allowed` that `sides` names.
  // `row_of(y)` gives row y's bytes (indexed by x), asked for only for the rows the flood reaches,
  // so a caller may build them on demand. `seen` becomes the box of the pixels visited (all of
  // them when false). No allocation once the buffers have grown.
  template <class RowOf>
  bool reaches(const cv::Rect& allowed, cv::Point seed, Sides sides, cv::Rect& seen, RowOf&& row_of);
  // The same over the rows of `binary` (CV_8UC1), `allowed` inside it.
  bool reaches(const cv::Mat& binary, const cv::Rect& allowed, cv::Point seed, Sides sides, cv::Rect& seen) {
    CV_Assert(binary.type() == CV_8UC1 && (allowed & cv::Rect(0, 0, binary.cols, binary.rows)) == allowed);
    return reaches(allowed, seed, sides, seen, [&](int y) { return binary.ptr<uint8_t>(y); });
  }

 private:
  MatBuffer visited_buffer_;
  std::vector<cv::Point> seeds_;
};

template <class RowOf>
bool SpanFlood::reaches(const cv::Rect& allowed, cv::Point seed, Sides sides, cv::Rect& seen, RowOf&& row_of) {
  CV_Assert(allowed.contains(seed) && row_of(seed.y)[seed.x] != 0);
  // Visited marks in allowed's own coordinates: column x of row y at visited(y - top, x - left).
  cv::Mat visited = visited_buffer_.view(allowed.size(), CV_8UC1);
  set_zero(visited);
  const int first_x = allowed.x, last_x = allowed.br().x - 1, first_y = allowed.y, last_y = allowed.br().y - 1;
  int x0 = seed.x, x1 = seed.x, y0 = seed.y, y1 = seed.y;
  seeds_.clear();
  seeds_.push_back(seed);
  bool reached = false;
  while (!seeds_.empty() && !reached) {
    const cv::Point p = seeds_.back();
    seeds_.pop_back();
    uint8_t* done = visited.ptr<uint8_t>(p.y - first_y);
    if (done[p.x - first_x] != 0) continue;  // its run was flooded from another seed
    // The whole run through the seed: runs are marked whole, so none of it is visited yet.
    const uint8_t* row = row_of(p.y);
    int a = p.x;
    while (a > first_x && row[a - 1] != 0) --a;
    const int b = next_of_kind(row, p.x, last_x + 1, false) - 1;
    std::fill(done + (a - first_x), done + (b + 1 - first_x), uint8_t{1});
    x0 = std::min(x0, a);
    x1 = std::max(x1, b);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
    reached = (sides.left && a == first_x) || (sides.right && b == last_x) || (sides.top && p.y == first_y) ||
              (sides.bottom && p.y == last_y);
    // One seed per run of the rows above and below that touches this one, diagonals included: a
    // run is unvisited if its first pixel in the span is (runs are marked whole).
    for (const int y : {p.y - 1, p.y + 1}) {
      if (y < first_y || y > last_y) continue;
      const uint8_t* next = row_of(y);
      const uint8_t* next_done = visited.ptr<uint8_t>(y - first_y);
      const int end = std::min(b + 1, last_x) + 1;
      for (int x = next_of_kind(next, std::max(a - 1, first_x), end, true); x < end;
           x = next_of_kind(next, next_of_kind(next, x, end, false), end, true)) {
        if (next_done[x - first_x] == 0) seeds_.emplace_back(x, y);
      }
    }
  }
  seen = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  return reached;
}

}  // namespace glassfuse
