#include "glassfuse/plane_cut.hpp"

#include "glassfuse/simd_clones.hpp"

namespace glassfuse {

namespace {

// File-local, so that its AVX2 clone links under clang too (which exports no plain symbol for a
// multiversioned function that other files call).
GLASSFUSE_SIMD_CLONES void cut_by_plane(const cv::Mat& unfiltered, const cv::Mat& sonar_filtered, cv::Point2f speckle,
                                        double speckle_depth_m, const CameraIntrinsics& k, const PlaneCutParams& params,
                                        cv::Mat& occupied) {
  CV_Assert(unfiltered.type() == CV_32FC1 && sonar_filtered.type() == CV_8UC1);
  occupied.create(unfiltered.size(), CV_8UC1);
  // The pane through the speckle's point d_s (x_s, y_s, 1), perpendicular to that ray: a pixel ray
  // z (x, y, 1) meets it at z = d_s (1 + x_s^2 + y_s^2) / (1 + x_s x + y_s y).
  const float xs = static_cast<float>((speckle.x - k.cx) / k.fx), ys = static_cast<float>((speckle.y - k.cy) / k.fy);
  const float numerator = static_cast<float>(speckle_depth_m) * (1.f + xs * xs + ys * ys);
  const float margin = static_cast<float>(params.margin_m), far = static_cast<float>(params.max_range_m);
  const float x_step = xs / static_cast<float>(k.fx), x_origin = -x_step * static_cast<float>(k.cx);
  // Locals, not cols: the byte output may alias the Mat, which would stop the loops vectorising.
  const int rows = unfiltered.rows, cols = unfiltered.cols;
  for (int v = 0; v < rows; ++v) {
    const float* depth = unfiltered.ptr<float>(v);
    const uint8_t* kept = sonar_filtered.ptr<uint8_t>(v);
    uint8_t* out = occupied.ptr<uint8_t>(v);
    const float y_term = 1.f + ys * static_cast<float>((v - k.cy) / k.fy) + x_origin;
    // With D = 1 + xs x + ys y > 0 the plane lies at N / D; both tests are multiplied out by D so
    // that the row has no division. Branch-free, one loop per mode, so that each vectorises.
    if (params.enabled) {
      for (int u = 0; u < cols; ++u) {
        const float denominator = y_term + x_step * static_cast<float>(u);
        const bool on_plane = (denominator > 1e-3f) & (numerator <= far * denominator);
        const bool bounds = (depth[u] > 0.f) & (depth[u] * denominator <= numerator + margin * denominator);
        out[u] = static_cast<uint8_t>(!on_plane | bounds);
      }
    } else {
      for (int u = 0; u < cols; ++u) {
        const float denominator = y_term + x_step * static_cast<float>(u);
        const bool on_plane = (denominator > 1e-3f) & (numerator <= far * denominator);
        const uint8_t keep = static_cast<uint8_t>(-static_cast<int>(on_plane));  // 0xff or 0
        out[u] = static_cast<uint8_t>((kept[u] & keep) | (1 & ~keep));
      }
    }
  }
}

}  // namespace

void plane_bounded_occupancy(const cv::Mat& unfiltered, const cv::Mat& sonar_filtered, cv::Point2f speckle,
                             double speckle_depth_m, const CameraIntrinsics& k, const PlaneCutParams& params,
                             cv::Mat& occupied) {
  cut_by_plane(unfiltered, sonar_filtered, speckle, speckle_depth_m, k, params, occupied);
}

}  // namespace glassfuse
