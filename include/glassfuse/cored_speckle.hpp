#pragma once
// Stage 4 for a speckle with a saturated core (docs/pipeline.md, "Saturated cores and halos"). The
// lens spreads a specular return into a halo that is radially symmetric about its core (the
// scattering PSF is), so the speckle is measured as the disk around the core out to where the
// returns stop filling their ring: a halo that reaches the pane's frame, or grows past the radius
// law, leaves that disk round while the blob as a whole runs out of its patch and is not round.
#include <vector>
#include <opencv2/core.hpp>

namespace glassfuse {

struct CoredDisk {
  bool found = false;
  cv::Point2f centre;
  double radius_px = 0;  // the last ring (1 px wide) whose share of blob pixels is >= min_ring_fill
  double fill = 0;       // share of blob pixels inside that radius
  cv::Rect bbox;         // the disk's box, clipped to the image
  // The halo's fringe: past the disk, its returns thin out in dropouts (the amplitude falls through
  // the validity threshold with noise) until a ring holds less than a quarter of them, at most 1.5
  // disk radii out. What lies beyond is what the speckle floats in (the empty-space check's box).
  double fringe_radius_px = 0;
  cv::Rect fringe_bbox;
  bool reaches_limit = false;  // the disk went on to max_radius_px: its edge was not seen
};

class CoredDiskMeasure {
 public:
  // Blob pixels: returns within `band_m` of `depth_m`, and core pixels (`core`, CV_8UC1, non-zero).
  // Rings from `centre` out to `max_radius_px`; a ring with less than `min_ring_fill` of its pixels
  // in the blob ends the disk.
  CoredDisk measure(const cv::Mat& metric, const cv::Mat& core, cv::Point2f centre, float depth_m, float band_m,
                    int max_radius_px, double min_ring_fill);

 private:
  std::vector<int> ring_total_, ring_filled_;
};

}  // namespace glassfuse
