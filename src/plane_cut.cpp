#include "glassfuse/plane_cut.hpp"

namespace glassfuse {

void plane_bounded_occupancy(const cv::Mat& unfiltered, const cv::Mat& sonar_filtered, cv::Point2f speckle,
                             double speckle_depth_m, const CameraIntrinsics& k, const PlaneCutParams& params,
                             cv::Mat& occupied) {
  CV_Assert(unfiltered.type() == CV_32FC1 && sonar_filtered.type() == CV_8UC1);
  occupied.create(unfiltered.size(), CV_8UC1);
  // The pane through the speckle's point d_s (x_s, y_s, 1), perpendicular to that ray: a pixel ray
  // z (x, y, 1) meets it at z = d_s (1 + x_s^2 + y_s^2) / (1 + x_s x + y_s y).
  const double xs = (speckle.x - k.cx) / k.fx, ys = (speckle.y - k.cy) / k.fy;
  const double numerator = speckle_depth_m * (1.0 + xs * xs + ys * ys);
  const float margin = static_cast<float>(params.margin_m), far = static_cast<float>(params.max_range_m);
  for (int v = 0; v < unfiltered.rows; ++v) {
    const float* depth = unfiltered.ptr<float>(v);
    const uint8_t* kept = sonar_filtered.ptr<uint8_t>(v);
    uint8_t* out = occupied.ptr<uint8_t>(v);
    const double y_term = 1.0 + ys * (v - k.cy) / k.fy;
    const double x_step = xs / k.fx;
    for (int u = 0; u < unfiltered.cols; ++u) {
      const double denominator = y_term + x_step * (u - k.cx);
      // Where the ray runs parallel to the pane or meets it beyond the ToF's range, no pane.
      const float plane = denominator > 1e-3 ? static_cast<float>(numerator / denominator) : 0.f;
      if (!(plane > 0.f && plane <= far)) {
        out[u] = 1;
      } else if (params.enabled) {
        out[u] = (depth[u] > 0.f && depth[u] <= plane + margin) ? 1 : 0;
      } else {
        out[u] = kept[u];
      }
    }
  }
}

}  // namespace glassfuse
