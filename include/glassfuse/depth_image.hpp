#pragma once
// Depth at the library boundary: 16UC1 millimetres or 32FC1 metres, with pinhole intrinsics.
// 0, NaN, inf and negative values all mean "no return".
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <opencv2/core.hpp>
#include <string_view>

namespace glassfuse {

enum class DepthEncoding { kMillimetres16U, kMetres32F };

// "16UC1" / "32FC1" as in sensor_msgs/Image; nullopt for anything else.
std::optional<DepthEncoding> parse_encoding(std::string_view text);
std::string_view encoding_name(DepthEncoding encoding);
int encoding_cv_type(DepthEncoding encoding);
int encoding_bytes_per_pixel(DepthEncoding encoding);

template <class T>
struct DepthTraits;

template <>
struct DepthTraits<uint16_t> {
  static constexpr DepthEncoding kEncoding = DepthEncoding::kMillimetres16U;
  // Metres; 0 for no return.
  static float to_metres(uint16_t raw) { return static_cast<float>(raw) * 0.001f; }
  // 0 for no return: metres <= 0 or NaN, or beyond 65.5 m. Round half up (metres > 0 where it
  // counts), no libm call, and no branch, so a loop over it vectorises (the fused output's write).
  static uint16_t from_metres(float metres) {
    const float mm = metres * 1000.f + 0.5f;
    const float kept = ((metres > 0.f) & (mm < 65535.f)) ? mm : 0.f;
    return static_cast<uint16_t>(static_cast<int32_t>(kept));
  }
};

template <>
struct DepthTraits<float> {
  static constexpr DepthEncoding kEncoding = DepthEncoding::kMetres32F;
  static float to_metres(float raw) { return std::isfinite(raw) && raw > 0.f ? raw : 0.f; }
  static float from_metres(float metres) {
    return metres > 0.f ? metres : std::numeric_limits<float>::quiet_NaN();
  }
};

struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// One ToF frame. `depth` is CV_16UC1 (mm) or CV_32FC1 (m); the pipeline does not keep it.
// `amplitude` is optional (empty when the driver publishes none): the ToF's amplitude / IR
// intensity image beside the depth, CV_16UC1 of the depth's size, as the drivers' mono16 images
// (pmd royale's amplitude, pico_flexx_driver's image_mono16, Azure Kinect IR). A pixel at or above
// the pipeline's `amplitude.saturated_at` is a saturated return (docs/pipeline.md, "Amplitude").
struct DepthFrameView {
  cv::Mat depth;
  cv::Mat amplitude;
  CameraIntrinsics intrinsics;
  int64_t stamp_ns = 0;
};

// One ultrasonic reading (sensor_msgs/Range semantics).
struct SonarReading {
  double range_m = 0;
  int64_t stamp_ns = 0;
  double min_range_m = 0.15;  // MB1020: 6 in
  double max_range_m = 6.45;  // MB1020: 254 in
};

}  // namespace glassfuse
