#pragma once
// Stage 1: the sonar range removes what lies behind the pane (paper, Speckle Detection section).
#include <optional>
#include <opencv2/core.hpp>

#include "glassfuse/depth_image.hpp"

namespace glassfuse {

struct SonarFilterParams {
  bool enabled = true;       // preset 1 runs without it
  double margin_m = 0.1;     // paper: "a small threshold above the sonar's measurement", 0.1 m
  // The paper's proposed mitigation for angled panes: the margin grows by
  // angle_gain * range * |x| where x = (u - cx) / fx of the last confirmed speckle. 0 = paper.
  double angle_gain = 0.0;
  double max_age_s = 0.2;    // a reading further than this from the frame stamp is stale
};

enum class SonarStatus { kUsed, kDisabled, kMissing, kInvalid, kStale };
const char* sonar_status_name(SonarStatus status);

// The frame's stamp minus the reading's, s (< 0: a reading after the frame).
double sonar_age_s(const SonarReading& sonar, int64_t frame_stamp_ns);

// Whether the reading may filter a frame stamped `frame_stamp_ns`.
SonarStatus assess_sonar(const std::optional<SonarReading>& sonar, int64_t frame_stamp_ns,
                         const SonarFilterParams& params);

// Depth beyond which pixels are removed, metres.
double sonar_cutoff_m(double range_m, double speckle_offset_x, const SonarFilterParams& params);

// Zeroes every pixel of `metric` (CV_32FC1, metres, 0 = none) deeper than `cutoff_m`.
// Returns how many pixels it removed.
int apply_sonar_filter(cv::Mat& metric, double cutoff_m);

}  // namespace glassfuse
