#pragma once
// Hand-made depth frames for the stage tests: a wall with a framed, empty glass pane and a speckle.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "glassfuse/depth_image.hpp"

namespace glassfuse::test {

inline CameraIntrinsics vga_intrinsics() {
  // 640x480 with 56 x 44 deg field of view, as the PMD Flexx2 VGA.
  CameraIntrinsics k;
  k.fx = 320.0 / std::tan(28.0 * CV_PI / 180.0);
  k.fy = 240.0 / std::tan(22.0 * CV_PI / 180.0);
  k.cx = 319.5;
  k.cy = 239.5;
  return k;
}

// Metres (CV_32FC1). Everything is wall at `wall_m` except the pane (empty) inside `pane`.
inline cv::Mat framed_pane(cv::Rect pane, float wall_m = 2.0f) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(wall_m));
  depth(pane).setTo(0.f);
  return depth;
}

// A round speckle of returns at `depth_m`, radius `radius` px, with an empty (saturated) core.
inline void draw_speckle(cv::Mat& depth, cv::Point2f centre, float radius, float depth_m, float core_radius = 0.f) {
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const float dx = static_cast<float>(x) - centre.x, dy = static_cast<float>(y) - centre.y;
      const float d2 = dx * dx + dy * dy;
      if (d2 <= radius * radius) depth.at<float>(y, x) = d2 <= core_radius * core_radius ? 0.f : depth_m;
    }
  }
}

// The validity map (1 = a return) of a metric depth image, as the pipeline builds it.
inline cv::Mat valid_of(const cv::Mat& metres) {
  cv::Mat valid;
  cv::compare(metres, 0.f, valid, cv::CMP_GT);
  return valid / 255;
}

inline cv::Mat to_millimetres(const cv::Mat& metres) {
  cv::Mat mm(metres.size(), CV_16UC1);
  for (int y = 0; y < metres.rows; ++y)
    for (int x = 0; x < metres.cols; ++x)
      mm.at<uint16_t>(y, x) = DepthTraits<uint16_t>::from_metres(metres.at<float>(y, x));
  return mm;
}

inline DepthFrameView frame_of(const cv::Mat& depth, int64_t stamp_ns) {
  DepthFrameView frame;
  frame.depth = depth;
  frame.intrinsics = vga_intrinsics();
  frame.stamp_ns = stamp_ns;
  return frame;
}

inline SonarReading sonar_at(double range_m, int64_t stamp_ns) {
  SonarReading sonar;
  sonar.range_m = range_m;
  sonar.stamp_ns = stamp_ns;
  return sonar;
}

constexpr int64_t kFramePeriodNs = 100'000'000;  // 10 Hz

}  // namespace glassfuse::test
