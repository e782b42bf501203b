#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "glassfuse/speckle_detector.hpp"
#include "synthetic.hpp"

namespace glassfuse::test {
namespace {

void expect_equal_to_filter2d(const cv::Mat& valid, const SpeckleParams& params, const cv::Rect& roi) {
  SpeckleDetector detector(params);
  detector.compute_responses(valid, roi);
  cv::Mat as_float, disk_ref, ring_ref;
  valid.convertTo(as_float, CV_32F);
  cv::filter2D(as_float, disk_ref, CV_32F, bright_disk_kernel(params.r_bright), cv::Point(-1, -1), 0,
               cv::BORDER_CONSTANT);
  cv::filter2D(as_float, ring_ref, CV_32F, dark_ring_kernel(params.r_in, params.r_out), cv::Point(-1, -1), 0,
               cv::BORDER_CONSTANT);
  EXPECT_LE(cv::norm(detector.disk_response(), disk_ref(roi), cv::NORM_INF), 1e-5);
  EXPECT_LE(cv::norm(detector.ring_response(), ring_ref(roi), cv::NORM_INF), 1e-5);
}

TEST(SpeckleDetector, KernelsAreThePapersNormalisedDiskAndRing) {
  const cv::Mat disk = bright_disk_kernel(21), ring = dark_ring_kernel(11, 21);
  EXPECT_EQ(disk.rows, 43);
  EXPECT_NEAR(cv::sum(disk)[0], 1.0, 1e-6);
  EXPECT_NEAR(cv::sum(ring)[0], 1.0, 1e-6);
  EXPECT_GT(disk.at<float>(21, 21), 0.f);
  EXPECT_EQ(ring.at<float>(21, 21), 0.f);           // centre: inside r_in
  EXPECT_EQ(ring.at<float>(21, 21 + 11), 0.f);      // on r_in: excluded (r_in < r)
  EXPECT_GT(ring.at<float>(21, 21 + 12), 0.f);
  EXPECT_GT(ring.at<float>(21, 21 + 21), 0.f);      // on r_out: included
  EXPECT_EQ(disk.at<float>(0, 0), 0.f);
}

TEST(SpeckleDetector, FastResponsesEqualFilter2DOnRandomImage) {
  std::mt19937 random(5);
  cv::Mat valid(480, 640, CV_8UC1);
  for (int y = 0; y < valid.rows; ++y)
    for (int x = 0; x < valid.cols; ++x) valid.at<uint8_t>(y, x) = (random() % 3 == 0) ? 1 : 0;
  expect_equal_to_filter2d(valid, SpeckleParams{}, cv::Rect(120, 90, 400, 300));
  // ROI touching the image border: the kernel reads zeros outside, as BORDER_CONSTANT 0.
  expect_equal_to_filter2d(valid, SpeckleParams{}, cv::Rect(0, 0, 640, 480));
  SpeckleParams other;
  other.r_bright = 15;
  other.r_in = 6;
  other.r_out = 18;
  expect_equal_to_filter2d(valid, other, cv::Rect(7, 300, 200, 180));
}

TEST(SpeckleDetector, FastResponsesEqualFilter2DOnSyntheticSpeckle) {
  cv::Mat depth = framed_pane(cv::Rect(100, 60, 440, 360));
  draw_speckle(depth, {330.f, 250.f}, 16.f, 2.0f, 5.f);
  expect_equal_to_filter2d(valid_of(depth), SpeckleParams{}, cv::Rect(120, 90, 400, 300));
}

TEST(SpeckleDetector, FindsASyntheticSpeckleWithinOnePixel) {
  for (const float core : {0.f, 5.f}) {
    cv::Mat depth = framed_pane(cv::Rect(100, 60, 440, 360));
    const cv::Point2f centre(347.f, 221.f);
    draw_speckle(depth, centre, 17.f, 1.8f, core);
    SpeckleDetector detector;
    const auto& candidates = detector.detect(valid_of(depth), cv::Rect(120, 90, 400, 300));
    ASSERT_FALSE(candidates.empty()) << "core " << core;
    EXPECT_LE(cv::norm(candidates.front().pixel - centre), 1.0) << "core " << core;
    EXPECT_GE(candidates.front().disk_score, 0.3f);
    EXPECT_LE(candidates.front().disk_score, 0.9f);
  }
}

TEST(SpeckleDetector, AFullWallGivesNoCandidate) {
  // Response 1.0 everywhere: above score_max, so no peak.
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(1.5f));
  SpeckleDetector detector;
  EXPECT_TRUE(detector.detect(valid_of(depth), cv::Rect(120, 90, 400, 300)).empty());
}

}  // namespace
}  // namespace glassfuse::test
