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

 private:
  void trace(int x0, int y0);
  template <class EdgeFn>
  void for_each_edge(int contour, EdgeFn&& edge) const;  // edge(a, b) for each edge of the closed polygon
  int owner_of_blob(int blob) const;        // the outermost blob around blob `blob` (itself if outer)
  int owner_of_background(int part) const;  // the same for a background part; 0 = the outside
  MatBuffer filled_buffer_;
  cv::Mat filled_;
  RowBits bits_;                            // the patch inside a one-pixel empty border, as bits
  RunLabels blobs_, background_;
  std::vector<int> contour_blob_;            // per contour, its blob's label
  std::vector<int> contour_begin_{0};        // per contour, its first point; one past the last
  std::vector<cv::Point> points_;
  mutable std::vector<int> blob_owner_, background_owner_;  // memo, -1 = not known yet
};

}  // namespace glassfuse
