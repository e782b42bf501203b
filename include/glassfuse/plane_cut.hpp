#pragma once
// Stage 7, first step: once a speckle is confirmed its pane's plane is known, so what the region
// segmentation may grow into is decided against the plane at each pixel rather than against one
// constant sonar cut. A return behind the plane is seen through the glass; a return on or in front
// of it (the frame, the wall the pane is set in, an object before the pane) bounds the pane.
#include <opencv2/core.hpp>

#include "glassfuse/depth_image.hpp"

namespace glassfuse {

struct PlaneCutParams {
  bool enabled = true;        // false: segment the sonar-filtered validity map (the paper)
  double margin_m = 0.05;     // a return up to this far behind the plane still bounds the pane
  double max_range_m = 4.0;   // the ToF's range: the pane is not extended where its plane lies beyond
};

// Writes `occupied` (CV_8UC1): 1 where a pixel bounds the pane, 0 where the pane may be.
// `unfiltered` is the frame in metres before the sonar filter (0 = no return); `sonar_filtered`
// its sonar-filtered validity (used when the cut is disabled). The plane is the one through the
// speckle's point, perpendicular to its ray (docs/pipeline.md, stage 8).
void plane_bounded_occupancy(const cv::Mat& unfiltered, const cv::Mat& sonar_filtered, cv::Point2f speckle,
                             double speckle_depth_m, const CameraIntrinsics& intrinsics, const PlaneCutParams& params,
                             cv::Mat& occupied);

}  // namespace glassfuse
