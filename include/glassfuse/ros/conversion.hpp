#pragma once
// ROS 2 messages <-> the library's types: depth images, intrinsics, sonar readings, fused output.
// The one place that knows both sides; the algorithm library never sees a ROS type.
#include <opencv2/core.hpp>
#include <string>

#include "glassfuse/depth_image.hpp"
#include "glassfuse/ros/messages.hpp"

namespace glassfuse::ros {

// What a depth conversion dropped: 32FC1 pixels that were NaN, infinite, not positive or beyond
// the 16-bit millimetre range (65.535 m) become 0 = no return and are counted here.
struct DepthConversionStats {
  uint64_t invalid_pixels = 0;
  uint64_t out_of_range_pixels = 0;
};

// The image as CV_16UC1 millimetres, 0 = no return. Encodings: 16UC1 and mono16 (mm, either byte
// order), 32FC1 (m, NaN = no return). Anything else is a MessageError naming the encoding.
cv::Mat depth_to_millimetres(const sensor_msgs::msg::Image& image, DepthConversionStats& stats);

// An amplitude / IR image (mono16 or 16UC1, either byte order) as CV_16UC1; a MessageError for
// any other encoding or sizes that do not add up.
cv::Mat amplitude_of(const sensor_msgs::msg::Image& image);

// compressed_depth_image_transport's "16UC1; compressedDepth" (optionally "... png"): a 12-byte
// config header, then a 16-bit PNG in millimetres. 32FC1's inverse-depth PNG and RVL are refused.
cv::Mat compressed_depth_to_millimetres(const sensor_msgs::msg::CompressedImage& image);

// fx, fy, cx, cy from K; a MessageError if they are not finite and positive (an uncalibrated camera
// publishes K = 0).
CameraIntrinsics intrinsics_of(const sensor_msgs::msg::CameraInfo& info);

// The other way, for MCAP and the wire.
sensor_msgs::msg::Image image_message(const cv::Mat& image, int64_t stamp_ns, const std::string& frame_id);  // 16UC1, 32FC1 or mono8
sensor_msgs::msg::CameraInfo camera_info_message(int width, int height, const CameraIntrinsics& intrinsics,
                                                 int64_t stamp_ns, const std::string& frame_id);
sensor_msgs::msg::Range range_message(const SonarReading& reading, double field_of_view, const std::string& frame_id);

}  // namespace glassfuse::ros
