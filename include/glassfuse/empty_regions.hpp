#pragma once
// Stage 7: the empty regions of the filtered depth, merged by non-maximum suppression, and the one
// that holds a confirmed speckle (paper, Transparent Plane Reprojection).
#include <climits>
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/run_labels.hpp"

namespace glassfuse {

struct EmptyRegionParams {
  int min_area_px = 400;     // smaller empty components are noise, not panes
  double nms_overlap = 0.5;  // boxes with at least this IoU are one region
  double nms_min_fill = 0.5; // only components filling this much of their box take part in the NMS
  int probe_gap_px = 3;      // the region is read this far outside the speckle's bbox
};

class EmptyRegionSegmenter {
 public:
  explicit EmptyRegionSegmenter(const EmptyRegionParams& params = {}) : params_(params) {}

  // Labels the empty (0) pixels of `valid` (CV_8UC1, 0 = empty) and merges redundant regions.
  void segment(const cv::Mat& valid);
  // The merged region around `speckle_bbox`; -1 if the speckle borders no large empty region.
  int region_around(const cv::Rect& speckle_bbox) const;
  // True where a pixel belongs to merged region `region`.
  bool in_region(int label, int region) const { return label > 0 && group_[label] == region; }
  // The empty pixels' components, by runs (labels as cv::connectedComponents numbers them).
  const RunLabels& runs() const { return runs_; }
  cv::Rect region_box(int region) const { return group_box_[region]; }
  int region_count() const { return static_cast<int>(group_box_.size()); }

 private:
  struct ComponentStats {
    int area = 0;
    int x0 = INT_MAX, y0 = INT_MAX, x1 = -1, y1 = -1;  // inclusive bounds
  };
  int find(int label) const;
  EmptyRegionParams params_;
  RunLabels runs_;
  cv::Size size_;
  std::vector<ComponentStats> stats_;  // per label
  std::vector<int> parent_;      // union-find over labels
  std::vector<int> group_;       // label -> merged region index, -1 = too small
  std::vector<cv::Rect> group_box_;
};

}  // namespace glassfuse
