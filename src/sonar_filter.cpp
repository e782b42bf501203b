#include "glassfuse/sonar_filter.hpp"

#include <cmath>

namespace glassfuse {

const char* sonar_status_name(SonarStatus status) {
  switch (status) {
    case SonarStatus::kUsed: return "used";
    case SonarStatus::kDisabled: return "disabled";
    case SonarStatus::kMissing: return "missing";
    case SonarStatus::kInvalid: return "invalid";
    case SonarStatus::kStale: return "stale";
  }
  return "unknown";
}

double sonar_age_s(const SonarReading& sonar, int64_t frame_stamp_ns) {
  return static_cast<double>(frame_stamp_ns - sonar.stamp_ns) * 1e-9;
}

SonarStatus assess_sonar(const std::optional<SonarReading>& sonar, int64_t frame_stamp_ns,
                         const SonarFilterParams& params) {
  if (!params.enabled) return SonarStatus::kDisabled;
  if (!sonar) return SonarStatus::kMissing;
  // The MB1020 reports its maximum range when nothing echoes: that is "no pane", not a range.
  if (!std::isfinite(sonar->range_m) || sonar->range_m < sonar->min_range_m || sonar->range_m >= sonar->max_range_m) {
    return SonarStatus::kInvalid;
  }
  if (std::abs(sonar_age_s(*sonar, frame_stamp_ns)) > params.max_age_s) return SonarStatus::kStale;
  return SonarStatus::kUsed;
}

double sonar_cutoff_m(double range_m, double speckle_offset_x, const SonarFilterParams& params) {
  return range_m + params.margin_m + params.angle_gain * range_m * std::abs(speckle_offset_x);
}

int apply_sonar_filter(cv::Mat& metric, double cutoff_m) {
  CV_Assert(metric.type() == CV_32FC1);
  const float cutoff = static_cast<float>(cutoff_m);
  int removed = 0;
  for (int y = 0; y < metric.rows; ++y) {
    float* row = metric.ptr<float>(y);
    for (int x = 0; x < metric.cols; ++x) {
      const bool beyond = row[x] > cutoff;
      removed += beyond;
      row[x] = beyond ? 0.f : row[x];
    }
  }
  return removed;
}

}  // namespace glassfuse
