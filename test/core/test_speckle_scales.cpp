// The scale-aware speckle stage: exact sums at every scale of the bank, speckles found at every
// radius a pane can give, and the sonar law choosing the scales.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "glassfuse/speckle_scales.hpp"
#include "synthetic.hpp"

namespace glassfuse::test {
namespace {

SpeckleParams mode(ScaleMode m) {
  SpeckleParams p;
  p.scale_mode = m;
  return p;
}

cv::Mat validity(const cv::Mat& metres) {
  cv::Mat valid;
  cv::compare(metres, 0.f, valid, cv::CMP_GT);
  return valid / 255;
}

// Every scale's responses equal cv::filter2D of its pyramid level with the normalised kernels
// (divided by the cell weight), at every pixel of the level's ROI.
TEST(SpeckleScales, EveryScaleEqualsFilter2DOnItsLevel) {
  std::mt19937 random(9);
  cv::Mat valid(480, 640, CV_8UC1);
  for (int y = 0; y < valid.rows; ++y)
    for (int x = 0; x < valid.cols; ++x) valid.at<uint8_t>(y, x) = (random() % 3 == 0) ? 1 : 0;
  ScaledSpeckleDetector detector(mode(ScaleMode::kMulti));
  const cv::Rect roi(120, 90, 400, 300);
  detector.detect(valid, roi, std::nullopt);
  ASSERT_EQ(detector.active_scales().size(), detector.scales().size());
  for (size_t i = 0; i < detector.scales().size(); ++i) {
    const SpeckleScale& s = detector.scales()[i];
    const int cell = 1 << s.level;
    cv::Mat level;
    detector.level_image(s.level).convertTo(level, CV_32F, 1.0 / (cell * cell));
    cv::Mat disk_ref, ring_ref;
    cv::filter2D(level, disk_ref, CV_32F, bright_disk_kernel(s.r_bright), cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
    cv::filter2D(level, ring_ref, CV_32F, dark_ring_kernel(s.r_in, s.r_out), cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
    const cv::Rect level_roi(roi.x / cell, roi.y / cell, (roi.width + cell - 1) / cell, (roi.height + cell - 1) / cell);
    EXPECT_LE(cv::norm(detector.detector(i).disk_response(), disk_ref(level_roi), cv::NORM_INF), 1e-5) << "scale " << i;
    EXPECT_LE(cv::norm(detector.detector(i).ring_response(), ring_ref(level_roi), cv::NORM_INF), 1e-5) << "scale " << i;
  }
}

TEST(SpeckleScales, BankCoversEightToFortyFivePixelsInThePapersProportions) {
  const auto bank = speckle_scales(mode(ScaleMode::kMulti));
  ASSERT_GE(bank.size(), 6u);
  EXPECT_NEAR(bank.front().speckle_radius_px, 8.0, 1e-9);
  EXPECT_GE(bank.back().speckle_radius_px * std::pow(2.0, 1.0 / 6), 45.0);
  for (const SpeckleScale& s : bank) {
    EXPECT_NEAR(static_cast<double>(s.r_in) / s.r_bright, 11.0 / 21.0, 0.08) << s.r_bright;
    EXPECT_EQ(s.r_out, s.r_bright);
    // The level keeps every kernel between one and two of the smallest: the cost per scale falls.
    EXPECT_GE(s.r_bright, 6);
    EXPECT_LE(s.r_bright, 12);
  }
  const auto fixed = speckle_scales(mode(ScaleMode::kFixed));
  ASSERT_EQ(fixed.size(), 1u);
  EXPECT_EQ(fixed[0].r_bright, 21);
  EXPECT_EQ(fixed[0].r_in, 11);
  EXPECT_EQ(fixed[0].level, 0);
}

// A speckle alone in the empty pane, solid or with a saturated core: the bank finds it at every
// radius from 8 to 45 px, the paper's single kernel only in its band.
TEST(SpeckleScales, MultiFindsSpecklesTheFixedKernelMisses) {
  const cv::Point2f centre(331.f, 236.f);
  int fixed_found = 0, multi_found = 0, tried = 0;
  for (float radius : {8.f, 10.f, 13.f, 17.f, 22.f, 28.f, 35.f, 45.f}) {
    for (float core : {0.f, 0.5f}) {
      cv::Mat depth = framed_pane(cv::Rect(40, 20, 560, 440));
      draw_speckle(depth, centre, radius, 1.5f, core * radius);
      const cv::Mat valid = validity(depth);
      auto near = [&](const std::vector<SpeckleCandidate>& found, int* kernel) {
        for (const auto& c : found) {
          // On the blob: the circularity stage segments it from there and takes its centroid.
          if (std::hypot(c.pixel.x - centre.x, c.pixel.y - centre.y) <= radius) {
            if (kernel) *kernel = c.kernel_radius;
            return true;
          }
        }
        return false;
      };
      ScaledSpeckleDetector multi(mode(ScaleMode::kMulti)), fixed(mode(ScaleMode::kFixed));
      int kernel = 0;
      const bool m = near(multi.detect(valid, cv::Rect(120, 90, 400, 300), std::nullopt), &kernel);
      EXPECT_TRUE(m) << "radius " << radius << " core " << core;
      if (m) {
        // The best pair comes from a kernel sized for this speckle (r_B ~ R / 0.82).
        EXPECT_GT(kernel, 0.8 * radius) << radius;
        EXPECT_LT(kernel, 2.0 * radius) << radius;
      }
      multi_found += m;
      fixed_found += near(fixed.detect(valid, cv::Rect(120, 90, 400, 300), std::nullopt), nullptr);
      ++tried;
    }
  }
  EXPECT_EQ(multi_found, tried);
  EXPECT_LE(fixed_found, tried / 2);  // the reason for the bank: 21 px sees only ~15-25 px speckles
}

TEST(SpeckleScales, SonarModeScoresTheScalesTheLawPredicts) {
  SpeckleParams p = mode(ScaleMode::kSonar);
  p.radius_at_1m_px = 30;
  p.radius_exponent = 1.0;
  p.radius_tolerance = 1.3;
  ScaledSpeckleDetector detector(p);
  const cv::Mat valid(480, 640, CV_8UC1, cv::Scalar(0));
  for (double range : {0.8, 1.5, 3.0}) {
    detector.detect(valid, cv::Rect(120, 90, 400, 300), range);
    const double expected = 30.0 / range;
    ASSERT_FALSE(detector.active_scales().empty());
    EXPECT_LT(detector.active_scales().size(), detector.scales().size());
    for (int i : detector.active_scales()) {
      const double r = detector.scales()[static_cast<size_t>(i)].speckle_radius_px;
      EXPECT_GE(r, expected / 1.3 - 1e-9) << range;
      EXPECT_LE(r, expected * 1.3 + 1e-9) << range;
    }
  }
  // No usable reading: the whole bank.
  detector.detect(valid, cv::Rect(120, 90, 400, 300), std::nullopt);
  EXPECT_EQ(detector.active_scales().size(), detector.scales().size());
  // A law outside the bank still scores its nearest scale.
  detector.detect(valid, cv::Rect(120, 90, 400, 300), 100.0);
  ASSERT_EQ(detector.active_scales().size(), 1u);
  EXPECT_EQ(detector.active_scales()[0], 0);
}

TEST(SpeckleScales, WallsAndEmptyPanesGiveNoCandidateAtAnyScale) {
  ScaledSpeckleDetector detector(mode(ScaleMode::kMulti));
  const cv::Mat wall(480, 640, CV_8UC1, cv::Scalar(1)), empty(480, 640, CV_8UC1, cv::Scalar(0));
  EXPECT_TRUE(detector.detect(wall, cv::Rect(120, 90, 400, 300), std::nullopt).empty());
  EXPECT_TRUE(detector.detect(empty, cv::Rect(120, 90, 400, 300), std::nullopt).empty());
}

}  // namespace
}  // namespace glassfuse::test
