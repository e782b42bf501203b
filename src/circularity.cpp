#include "glassfuse/circularity.hpp"

#include <cmath>

namespace glassfuse {

SpeckleBlob CircularityCheck::measure(const cv::Mat& metric, cv::Point2f candidate, int patch_radius,
                                      int close_radius) {
  CV_Assert(metric.type() == CV_32FC1);
  SpeckleBlob blob;
  const int cx = cvRound(candidate.x), cy = cvRound(candidate.y);
  const int r = patch_radius > 0 ? patch_radius : params_.patch_radius;
  const cv::Rect patch = cv::Rect(cx - r, cy - r, 2 * r + 1, 2 * r + 1) & cv::Rect(0, 0, metric.cols, metric.rows);
  if (patch.empty()) return blob;

  // The blob's depth: the nearest return to the candidate (the core may be saturated, i.e. empty).
  float reference = 0.f;
  int best = r * r + 1;
  for (int y = patch.y; y < patch.br().y; ++y) {
    const float* row = metric.ptr<float>(y);
    for (int x = patch.x; x < patch.br().x; ++x) {
      const int d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      if (row[x] > 0.f && d2 < best) {
        best = d2;
        reference = row[x];
      }
    }
  }
  if (reference <= 0.f) return blob;

  // Segment: returns within the depth band of the blob; everything else is background.
  const float band = static_cast<float>(params_.depth_band_m);
  binary_ = binary_buffer_.view(patch.size(), CV_8UC1);
  for (int y = 0; y < patch.height; ++y) {
    const float* row = metric.ptr<float>(patch.y + y);
    uint8_t* out = binary_.ptr<uint8_t>(y);
    for (int x = 0; x < patch.width; ++x) {
      const float d = row[patch.x + x];
      out[x] = (d > 0.f && std::abs(d - reference) <= band) ? 255 : 0;
    }
  }
  // The outline is read at the blob's own scale: a closing of `close_radius` (a fraction of the
  // kernel that found it) fills the pixel-sized notches that low-SNR dropouts cut into a rim, which
  // would otherwise lengthen the perimeter of a large speckle far more than that of a small one.
  contours_.find(close_radius > 0 ? closing_.apply(binary_, close_radius) : binary_);

  // The contour that encloses the candidate, else the one closest to it.
  const cv::Point2f local(candidate.x - static_cast<float>(patch.x), candidate.y - static_cast<float>(patch.y));
  int chosen = -1;
  double chosen_distance = -1e18;
  for (int i = 0; i < contours_.count(); ++i) {
    const double signed_distance = contours_.signed_distance(i, local);
    if (signed_distance > chosen_distance) {
      chosen_distance = signed_distance;
      chosen = i;
    }
  }
  if (chosen < 0) return blob;
  const double perimeter = contours_.perimeter(chosen);
  const double area = contours_.area(chosen);
  if (perimeter <= 0 || area <= 0) return blob;

  // Centroid and depth over everything inside the outer contour (the saturated core included).
  const cv::Mat& filled = contours_.fill(chosen);
  const cv::Rect local_box = contours_.bounding_box(chosen);
  double sum_x = 0, sum_y = 0, sum_depth = 0;
  int inside = 0, returns = 0;
  for (int y = local_box.y; y < local_box.br().y; ++y) {
    const uint8_t* in = filled.ptr<uint8_t>(y);
    const uint8_t* ret = binary_.ptr<uint8_t>(y);
    const float* depth = metric.ptr<float>(patch.y + y) + patch.x;
    for (int x = local_box.x; x < local_box.br().x; ++x) {
      if (in[x] == 0) continue;
      ++inside;
      sum_x += x;
      sum_y += y;
      if (ret[x] != 0) {
        sum_depth += depth[x];
        ++returns;
      }
    }
  }
  if (returns == 0) return blob;
  blob.found = true;
  blob.bbox = local_box + patch.tl();
  blob.centroid = cv::Point2f(static_cast<float>(sum_x / inside) + static_cast<float>(patch.x),
                              static_cast<float>(sum_y / inside) + static_cast<float>(patch.y));
  blob.depth_m = static_cast<float>(sum_depth / returns);
  blob.area_px = static_cast<float>(area);
  blob.circularity = static_cast<float>(4.0 * M_PI * area / (perimeter * perimeter));
  return blob;
}

}  // namespace glassfuse
