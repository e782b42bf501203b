#pragma once
// The outer outlines of the blobs in a small binary patch, as cv::findContours(RETR_EXTERNAL,
// CHAIN_APPROX_NONE) traces them (Suzuki and Abe's border following: 8-connected blobs, the
// 4-connected background), with the measures the circularity check needs: the signed distance of a
// point as cv::pointPolygonTest gives it, the closed perimeter (cv::arcLength), the area
// (cv::contourArea) and the filled outline (cv::drawContours FILLED). The distance and perimeter
// are computed in double where OpenCV uses float in places: they agree to ~1e-6, and the sign of
// a point within ~4e-6 px of an edge may differ. Our own so that a candidate
// costs no allocation once the buffers have grown: findContours allocates ~15 times per call.
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/mat_buffer.hpp"
#include "glassfuse/run_labels.hpp"

namespace glassfuse {

class OuterContours {
 public:
  // Finds the outer contour of every blob (non-zero pixels of CV_8UC1 `binary`) that no other blob
  // encloses; pixels outside the patch count as empty.
  void find(const cv::Mat& binary);
  // The same from the patch's bits inside a one-pixel empty border (RowBits::set_padded's
  // layout), which must stay unchanged until the contours' last use.
  void find(const RowBits& padded);
  // find() in two halves, for a caller that may not need the outlines: label_blobs() labels the
  // blobs only (blob_at and blob_box then work), trace_outer() the rest (every other member).
  void label_blobs(const cv::Mat& binary);
  void label_blobs(const RowBits& padded);
  void trace_outer();
  // The blob (1..) pixel (x, y) of the patch belongs to, 0 if none.
  int blob_at(int x, int y) const { return blobs_.label_at(x + 1, y + 1); }
  // The blob's pixels' bounding box (patch coordinates): its outer contour's box, if it is outer.
  cv::Rect blob_box(int blob) const;

  int count() const { return static_cast<int>(contour_begin_.size()) - 1; }
  // The contour's points (patch coordinates), in tracing order.
  const cv::Point* begin(int contour) const { return points_.data() + contour_begin_[static_cast<size_t>(contour)]; }
  const cv::Point* end(int contour) const { return points_.data() + contour_begin_[static_cast<size_t>(contour) + 1]; }

  // > 0 inside the contour, < 0 outside, 0 on it: the distance to its nearest edge.
  double signed_distance(int contour, cv::Point2f point) const;
  double perimeter(int contour) const;
  double area(int contour) const;
  cv::Rect bounding_box(int contour) const;
  // 255 inside the contour (the blob, its holes and whatever they hold), 0 elsewhere; the patch's
  // size, valid until the next call.
  const cv::Mat& fill(int contour);
  // The same pixels as runs, without the image: run(y, x0, x1) for pixels [x0, x1) of patch row
  // y, the rows in order and each row's runs in x order (a run may end where the next begins: the
  // blob's and its holes' runs are not joined).
  template <class RunFn>
  void for_each_filled_run(int contour, RunFn&& run) const;

 private:
  const RowBits& bits() const { return padded_ != nullptr ? *padded_ : own_bits_; }
  void trace(int x0, int y0);
  template <class EdgeFn>
  void for_each_edge(int contour, EdgeFn&& edge) const;  // edge(a, b) for each edge of the closed polygon
  int owner_of_blob(int blob) const;        // the outermost blob around blob `blob` (itself if outer)
  int owner_of_background(int part) const;  // the same for a background part; 0 = the outside
  MatBuffer filled_buffer_;
  cv::Mat filled_;
  RowBits own_bits_;                        // the patch inside a one-pixel empty border, as bits
  const RowBits* padded_ = nullptr;         // the caller's bits instead, if find() was given them
  RunLabels blobs_, background_;
  std::vector<int> contour_blob_;            // per contour, its blob's label
  std::vector<int> contour_begin_{0};        // per contour, its first point; one past the last
  std::vector<cv::Point> points_;
  mutable std::vector<int> blob_owner_, background_owner_;  // memo, -1 = not known yet
};

template <class RunFn>
void OuterContours::for_each_filled_run(int contour, RunFn&& run) const {
  const int owner = contour_blob_[static_cast<size_t>(contour)];
  const cv::Rect box = bounding_box(contour);  // patch coordinates: padded row y + 1
  const std::vector<RunLabels::Run>& blob_runs = blobs_.runs();
  const std::vector<RunLabels::Run>& hole_runs = background_.runs();
  for (int y = box.y + 1; y <= box.br().y; ++y) {
    // Both labellings' runs of the row are in x order: merged by their starts.
    int b = blobs_.row_begin(y), h = background_.row_begin(y);
    const int b_end = blobs_.row_begin(y + 1), h_end = background_.row_begin(y + 1);
    for (;;) {
      while (b < b_end && owner_of_blob(blob_runs[static_cast<size_t>(b)].label) != owner) ++b;
      while (h < h_end && owner_of_background(hole_runs[static_cast<size_t>(h)].label) != owner) ++h;
      if (b == b_end && h == h_end) break;
      const bool blob_first = h == h_end || (b < b_end && blob_runs[static_cast<size_t>(b)].x0 < hole_runs[static_cast<size_t>(h)].x0);
      const RunLabels::Run& r = blob_first ? blob_runs[static_cast<size_t>(b++)] : hole_runs[static_cast<size_t>(h++)];
      run(y - 1, r.x0 - 1, r.x1 - 1);
    }
  }
}

}  // namespace glassfuse
