#include "glassfuse/circularity.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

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
  binary_.create(patch.height, patch.width, CV_8UC1);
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
  const cv::Mat* outline = &binary_;
  if (close_radius > 0) {
    if (close_kernel_.rows != 2 * close_radius + 1) {
      close_kernel_ = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * close_radius + 1, 2 * close_radius + 1});
    }
    cv::morphologyEx(binary_, closed_, cv::MORPH_CLOSE, close_kernel_, {-1, -1}, 1, cv::BORDER_CONSTANT, 0);
    outline = &closed_;
  }
  cv::findContours(*outline, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);

  // The contour that encloses the candidate, else the one closest to it.
  const cv::Point2f local(candidate.x - static_cast<float>(patch.x), candidate.y - static_cast<float>(patch.y));
  int chosen = -1;
  double chosen_distance = -1e18;
  for (size_t i = 0; i < contours_.size(); ++i) {
    const double signed_distance = cv::pointPolygonTest(contours_[i], local, true);
    if (signed_distance > chosen_distance) {
      chosen_distance = signed_distance;
      chosen = static_cast<int>(i);
    }
  }
  if (chosen < 0) return blob;
  const std::vector<cv::Point>& contour = contours_[static_cast<size_t>(chosen)];
  const double perimeter = cv::arcLength(contour, true);
  const double area = cv::contourArea(contour);
  if (perimeter <= 0 || area <= 0) return blob;

  // Centroid and depth over everything inside the outer contour (the saturated core included).
  filled_.create(patch.height, patch.width, CV_8UC1);
  filled_.setTo(0);
  cv::drawContours(filled_, contours_, chosen, cv::Scalar(255), cv::FILLED);
  const cv::Rect local_box = cv::boundingRect(contour);
  double sum_x = 0, sum_y = 0, sum_depth = 0;
  int inside = 0, returns = 0;
  for (int y = local_box.y; y < local_box.br().y; ++y) {
    const uint8_t* in = filled_.ptr<uint8_t>(y);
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
