#pragma once
// Stage 4: a speckle is a round blob. Segments the depth patch around a candidate and measures
// C = 4 pi Area / Perimeter^2 of its outer contour (paper, Circularity Check).
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/binary_closing.hpp"
#include "glassfuse/mat_buffer.hpp"
#include "glassfuse/outer_contours.hpp"
#include "glassfuse/span_flood.hpp"

namespace glassfuse {

struct CircularityParams {
  double threshold = 0.5;     // preset 3: 0.5, preset 2: 0.56
  double depth_band_m = 0.15; // blob pixels lie within this of the blob's depth
  int patch_radius = 42;      // half size of the patch searched, pixels (2 r_out)
  double close_fraction = 0.1; // the outline is closed by this fraction of the kernel radius (0 = paper)
};

struct SpeckleBlob {
  cv::Rect bbox;              // image coordinates
  cv::Point2f centroid;
  float depth_m = 0;          // mean depth of the blob's returns
  float area_px = 0;          // area inside the outer contour (saturated core included)
  float circularity = 0;
  int core_pixels = 0;        // saturated core (SpeckleCores) inside the outer contour
  // Its outline meets a side of the patch that lies inside the image: the returns go on beyond
  // the patch, so the blob is the end of something larger (a pole's top, a banner, a band on the
  // glass), clipped round by the patch, not a speckle floating in empty space.
  bool runs_out_of_patch = false;
  bool found = false;         // false: no blob around the candidate
  // false: refused as running out of its patch before its outline was traced: no area nor
  // circularity, the centroid is the candidate, the depth the reference return's, the box the
  // part of the blob seen (see measure()).
  bool outline_measured = true;
};

class CircularityCheck {
 public:
  explicit CircularityCheck(const CircularityParams& params = {}) : params_(params) {}

  // `metric` is the filtered depth (CV_32FC1, metres, 0 = none).
  // `patch_radius` overrides the parameter (a larger kernel's candidate needs a larger patch);
  // `close_radius` > 0 closes the blob's mask by that many pixels before its outline is traced.
  // `core` (CV_8UC1 of metric's size, or empty): saturated core pixels, part of a blob at any depth
  // (they have none); its depth comes from its returns alone.
  SpeckleBlob measure(const cv::Mat& metric, cv::Point2f candidate, int patch_radius = 0, int close_radius = 0,
                      const cv::Mat& core = cv::Mat());
  // measure() refuses a blob that runs out of its patch before tracing its outline (the outcome is
  // the same: docs/pipeline.md, "Refused before its outline is traced"); on, it measures every
  // blob in full, for a listing of the refused blobs' sizes and roundness (process --explain).
  void set_measure_refused_blobs(bool on) { measure_refused_ = on; }
  bool measures_refused_blobs() const { return measure_refused_; }
  // How many blobs measure() has refused quickly, by where: before the closing (the flood) and after it.
  struct QuickRefusals {
    uint64_t before_closing = 0, after_closing = 0;
  };
  const QuickRefusals& quick_refusals() const { return quick_refusals_; }
  bool passes(const SpeckleBlob& blob) const { return blob.found && blob.circularity >= params_.threshold; }

  // 4 pi A / P^2 of the blob's pixels (returns within the band of `depth_m`, and core pixels)
  // inside the disk of `radius_px` about `centre`: a cored speckle's outline without the halo's
  // reach beyond it (cored_speckle.hpp). The largest outline in the disk; 0 if none.
  double disk_circularity(const cv::Mat& metric, const cv::Mat& core, cv::Point2f centre, double radius_px,
                          float depth_m);

 private:
  int blob_holding(cv::Point corner) const;
  void segment_rows_on_demand(const cv::Mat& metric, const cv::Mat& core, const cv::Rect& patch, float reference,
                              float band);
  const uint8_t* segmented_row(int y);
  struct Segmentation {
    const cv::Mat* metric = nullptr;
    const cv::Mat* core = nullptr;  // null: no saturated core
    cv::Rect patch;
    float reference = 0, band = 0;
  };
  Segmentation segment_;                // what segmented_row() segments
  std::vector<uint8_t> row_segmented_;  // per patch row: binary_'s row written
  CircularityParams params_;
  bool measure_refused_ = false;
  QuickRefusals quick_refusals_;
  MatBuffer binary_buffer_;
  cv::Mat binary_;  // the patch's returns within the depth band: 255, else 0
  BinaryClosing closing_;
  OuterContours contours_;
  SpanFlood flood_;
};

}  // namespace glassfuse
