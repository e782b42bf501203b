#include "glassfuse/circularity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "glassfuse/run_labels.hpp"
#include "glassfuse/simd_clones.hpp"

namespace glassfuse {

namespace {

// A squared distance from (cx, cy) to some return within r of it, -1 if none: the least over
// centred windows that double in size, so a speckle's nearby returns are found without a scan of
// the whole patch. It is an upper bound on the least over the whole disk (a window's corner lies
// up to h sqrt 2 away), so the caller then scans the square around the disk of that radius.
int nearest_return_d2(const cv::Mat& metric, const cv::Rect& patch, int cx, int cy, int r) {
  for (int h = std::min(4, r);; h = std::min(2 * h, r)) {
    int least = -1;
    for (int y = std::max(patch.y, cy - h); y < std::min(patch.br().y, cy + h + 1); ++y) {
      const float* row = metric.ptr<float>(y);
      for (int x = std::max(patch.x, cx - h); x < std::min(patch.br().x, cx + h + 1); ++x) {
        const int d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
        if (row[x] > 0.f && d2 <= r * r && (least < 0 || d2 < least)) least = d2;
      }
    }
    if (least >= 0 || h == r) return least;
  }
}

// One row of a blob's segmentation: 255 where the return lies within `band` of `reference` or
// (`saturated` non-null) the core is saturated, else 0. File-local so that it gets an AVX2 build
// (twice SSE2's lanes): the loop over the patches' rows was half of measure()'s own time. The
// same comparisons in every build, so the same bytes.
GLASSFUSE_SIMD_CLONES void circularity_segment_row(const float* __restrict row, const uint8_t* __restrict saturated,
                                                   int width, float reference, float band, uint8_t* __restrict out) {
  for (int x = 0; x < width; ++x) {
    const bool in_band = (row[x] > 0.f) & (std::abs(row[x] - reference) <= band);
    out[x] = static_cast<uint8_t>(-static_cast<int>(in_band));  // 255 or 0, branch-free
  }
  if (saturated != nullptr) {
    for (int x = 0; x < width; ++x) out[x] = saturated[x] != 0 ? uint8_t{255} : out[x];
  }
}

}  // namespace

// The blob whose outer outline is sure to be chosen for the point, without tracing any: one that
// holds all four pixels from `corner` (the point's pixel) to corner + (1, 1), one of them a return
// of the segmentation itself. The outline passes through its pixels' centres and steps diagonally
// only past an empty pixel, so the square between four set pixels lies inside (or on) it; the outer
// outlines' insides are disjoint, so every other outline is farther (a negative distance). If that
// blob lies in another's hole, the outer one holds the point and its box holds this one's. With the
// return, the outline's returns are not empty. 0 if no such blob.
int CircularityCheck::blob_holding(cv::Point corner) const {
  const int x = corner.x, y = corner.y;
  if (x < 0 || y < 0 || x + 1 >= binary_.cols || y + 1 >= binary_.rows) return 0;
  const int held = contours_.blob_at(x, y);
  if (held == 0 || contours_.blob_at(x + 1, y) != held || contours_.blob_at(x, y + 1) != held ||
      contours_.blob_at(x + 1, y + 1) != held) {
    return 0;
  }
  const uint8_t* top = binary_.ptr<uint8_t>(y);
  const uint8_t* bottom = binary_.ptr<uint8_t>(y + 1);
  return (top[x] | top[x + 1] | bottom[x] | bottom[x + 1]) != 0 ? held : 0;
}

// The rows of a blob's segmentation, each written when first asked for.
void CircularityCheck::segment_rows_on_demand(const cv::Mat& metric, const cv::Mat& core, const cv::Rect& patch,
                                              float reference, float band) {
  binary_ = binary_buffer_.view(patch.size(), CV_8UC1);
  row_segmented_.assign(static_cast<size_t>(patch.height), 0);
  segment_ = {&metric, core.empty() ? nullptr : &core, patch, reference, band};
}

const uint8_t* CircularityCheck::segmented_row(int y) {
  uint8_t* out = binary_.ptr<uint8_t>(y);
  if (row_segmented_[static_cast<size_t>(y)] == 0) {
    row_segmented_[static_cast<size_t>(y)] = 1;
    const cv::Rect& patch = segment_.patch;
    circularity_segment_row(segment_.metric->ptr<float>(patch.y + y) + patch.x,
                            segment_.core != nullptr ? segment_.core->ptr<uint8_t>(patch.y + y) + patch.x : nullptr,
                            patch.width, segment_.reference, segment_.band, out);
  }
  return out;
}

SpeckleBlob CircularityCheck::measure(const cv::Mat& metric, cv::Point2f candidate, int patch_radius,
                                      int close_radius, const cv::Mat& core) {
  CV_Assert(metric.type() == CV_32FC1);
  SpeckleBlob blob;
  const int cx = cvRound(candidate.x), cy = cvRound(candidate.y);
  const int r = patch_radius > 0 ? patch_radius : params_.patch_radius;
  const cv::Rect patch = cv::Rect(cx - r, cy - r, 2 * r + 1, 2 * r + 1) & cv::Rect(0, 0, metric.cols, metric.rows);
  if (patch.empty()) return blob;

  // The blob's depth: the nearest return to the candidate within r (the core may be saturated,
  // i.e. empty); of equally near ones the first in raster order.
  const int found_d2 = nearest_return_d2(metric, patch, cx, cy, r);
  if (found_d2 < 0) return blob;
  float reference = 0.f;
  int best = found_d2 + 1;
  const int reach = static_cast<int>(std::sqrt(static_cast<double>(found_d2)));
  for (int y = std::max(patch.y, cy - reach); y < std::min(patch.br().y, cy + reach + 1); ++y) {
    const float* row = metric.ptr<float>(y);
    for (int x = std::max(patch.x, cx - reach); x < std::min(patch.br().x, cx + reach + 1); ++x) {
      const int d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      if (row[x] > 0.f && d2 < best) {
        best = d2;
        reference = row[x];
      }
    }
  }

  const float band = static_cast<float>(params_.depth_band_m);
  const bool cored = !core.empty();
  const cv::Point2f local(candidate.x - static_cast<float>(patch.x), candidate.y - static_cast<float>(patch.y));
  // The pixel the candidate lies in (patch coordinates): both quick refusals start from the four
  // pixels from it to corner + (1, 1).
  const cv::Point corner(static_cast<int>(std::floor(local.x)), static_cast<int>(std::floor(local.y)));
  // The image's own edges do not count: a speckle there is clipped by the sensor, not joined. The
  // closing's erosion treats the outside as empty, so it pulls an outline up to its radius back
  // from the patch's side.
  const SpanFlood::Sides inside_image{patch.x > 0, patch.y > 0, patch.br().x < metric.cols, patch.br().y < metric.rows};
  const int edge = std::max(0, close_radius) + 1;
  auto runs_out = [&](const cv::Rect& box) {
    return (inside_image.left && box.x < edge) || (inside_image.top && box.y < edge) ||
           (inside_image.right && box.br().x > patch.width - edge) ||
           (inside_image.bottom && box.br().y > patch.height - edge);
  };
  auto refused = [&](const cv::Rect& seen) {
    blob.found = true;
    blob.runs_out_of_patch = true;
    blob.outline_measured = false;
    blob.bbox = seen + patch.tl();
    blob.centroid = candidate;
    blob.depth_m = reference;
    return blob;
  };
  // The patch is segmented row by row, as the quick refusal's flood reaches its rows: most such
  // blobs reach a side within half the patch's rows, and the rest is then never segmented.
  segment_rows_on_demand(metric, core, patch, reference, band);
  if (!measure_refused_ && !cored) {
    // Before the closing: it keeps every segmented pixel at least its radius inside the patch
    // (its kernel fits there), so the returns there that join the four around the candidate are
    // part of the closed blob that holds them (blob_holding, below), and their reaching the
    // innermost column or row the closing can leave set is that blob's running out.
    const int inset = std::max(0, close_radius);
    const cv::Rect inner(inset, inset, patch.width - 2 * inset, patch.height - 2 * inset);
    const int x = corner.x, y = corner.y;
    auto row_of = [&](int row) { return segmented_row(row); };
    const uint8_t* top = inner.contains(corner) && inner.contains(corner + cv::Point(1, 1)) ? row_of(y) : nullptr;
    const uint8_t* bottom = top != nullptr ? row_of(y + 1) : nullptr;
    if (top != nullptr && top[x] != 0 && top[x + 1] != 0 && bottom[x] != 0 && bottom[x + 1] != 0) {
      cv::Rect seen;
      if (flood_.reaches(inner, corner, inside_image, seen, row_of)) {
        ++quick_refusals_.before_closing;
        return refused(seen);
      }
    }
  }
  // Segment: returns within the depth band of the blob, and the saturated core; everything else
  // is background (the rows the flood did not reach).
  for (int y = 0; y < patch.height; ++y) segmented_row(y);
  // The outline is read at the blob's own scale: a closing of `close_radius` (a fraction of the
  // kernel that found it) fills the pixel-sized notches that low-SNR dropouts cut into a rim, which
  // would otherwise lengthen the perimeter of a large speckle far more than that of a small one.
  // The closing hands the contours its bits (the patch's byte image is not rebuilt for them).
  if (close_radius > 0) {
    contours_.label_blobs(closing_.apply_padded(binary_, close_radius));
  } else {
    contours_.label_blobs(binary_);
  }
  if (!measure_refused_ && !cored) {
    // After the closing (its dropouts filled): the closed blob's own box.
    const int held = blob_holding(corner);
    if (held > 0) {
      const cv::Rect box = contours_.blob_box(held);
      if (runs_out(box)) {
        ++quick_refusals_.after_closing;
        return refused(box);
      }
    }
  }
  contours_.trace_outer();

  // The contour that encloses the candidate, else the one closest to it.
  int chosen = -1;
  double chosen_distance = -1e18;
  for (int i = 0; i < contours_.count(); ++i) {
    const double signed_distance = contours_.signed_distance(i, local);
    // >=: of equally near contours the last traced wins, as with findContours, which lists its
    // contours in the reverse of the order it traces them.
    if (signed_distance >= chosen_distance) {
      chosen_distance = signed_distance;
      chosen = i;
    }
  }
  if (chosen < 0) return blob;
  const double perimeter = contours_.perimeter(chosen);
  const double area = contours_.area(chosen);
  if (perimeter <= 0 || area <= 0) return blob;

  // Centroid and depth over everything inside the outer contour (the saturated core included).
  const cv::Rect local_box = contours_.bounding_box(chosen);
  // The coordinates' sums in integers (exact, as their sums in doubles were: far below 2^53), so
  // that only the depth's sum is a chain of double additions, in the same order as before.
  int64_t sum_xi = 0, sum_yi = 0;
  double sum_depth = 0;
  int inside = 0, returns = 0, cores = 0;
  // Run by run of the filled outline, straight from the labels (no filled image), the rows in
  // order and each row's runs and pixels in x order: the depth's sum adds the same values in the
  // same order as a scan of the filled image did.
  contours_.for_each_filled_run(chosen, [&](int y, int x0, int x1) {
    const uint8_t* ret = binary_.ptr<uint8_t>(y);
    const float* depth = metric.ptr<float>(patch.y + y) + patch.x;
    const uint8_t* saturated = cored ? core.ptr<uint8_t>(patch.y + y) + patch.x : nullptr;
    inside += x1 - x0;
    sum_xi += static_cast<int64_t>(x0 + x1 - 1) * (x1 - x0) / 2;
    sum_yi += static_cast<int64_t>(y) * (x1 - x0);
    for (int x = x0; x < x1; ++x) {
      if (ret[x] != 0 && depth[x] > 0.f) {
        sum_depth += depth[x];
        ++returns;
      } else if (cored && saturated[x] != 0) {
        ++cores;
      }
    }
  });
  const double sum_x = static_cast<double>(sum_xi), sum_y = static_cast<double>(sum_yi);
  if (returns == 0) return blob;
  blob.found = true;
  blob.bbox = local_box + patch.tl();
  blob.centroid = cv::Point2f(static_cast<float>(sum_x / inside) + static_cast<float>(patch.x),
                              static_cast<float>(sum_y / inside) + static_cast<float>(patch.y));
  blob.depth_m = static_cast<float>(sum_depth / returns);
  blob.area_px = static_cast<float>(area);
  blob.core_pixels = cores;
  blob.circularity = static_cast<float>(4.0 * M_PI * area / (perimeter * perimeter));
  blob.runs_out_of_patch = runs_out(local_box);
  return blob;
}

double CircularityCheck::disk_circularity(const cv::Mat& metric, const cv::Mat& core, cv::Point2f centre, double radius_px,
                                          float depth_m) {
  const int r = static_cast<int>(std::ceil(radius_px));
  const int cx = cvRound(centre.x), cy = cvRound(centre.y);
  const cv::Rect box = cv::Rect(cx - r, cy - r, 2 * r + 1, 2 * r + 1) & cv::Rect(0, 0, metric.cols, metric.rows);
  if (box.empty()) return 0.0;
  const float band = static_cast<float>(params_.depth_band_m);
  const double r2 = radius_px * radius_px;
  binary_ = binary_buffer_.view(box.size(), CV_8UC1);
  for (int y = 0; y < box.height; ++y) {
    const float* m = metric.ptr<float>(box.y + y) + box.x;
    const uint8_t* c = core.ptr<uint8_t>(box.y + y) + box.x;
    uint8_t* out = binary_.ptr<uint8_t>(y);
    const double dy = box.y + y - centre.y;
    for (int x = 0; x < box.width; ++x) {
      const double dx = box.x + x - centre.x;
      const bool blob = (c[x] != 0) || (m[x] > 0.f && std::abs(m[x] - depth_m) <= band);
      out[x] = blob && dx * dx + dy * dy <= r2 ? uint8_t{255} : uint8_t{0};
    }
  }
  contours_.find(binary_);
  double best_area = 0, best = 0;
  for (int i = 0; i < contours_.count(); ++i) {
    const double area = contours_.area(i), perimeter = contours_.perimeter(i);
    if (area > best_area && perimeter > 0) {
      best_area = area;
      best = 4.0 * M_PI * area / (perimeter * perimeter);
    }
  }
  return best;
}

}  // namespace glassfuse
