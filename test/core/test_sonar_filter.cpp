#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "glassfuse/sonar_filter.hpp"
#include "synthetic.hpp"

namespace glassfuse::test {
namespace {

TEST(SonarFilter, RemovesExactlyThePixelsBeyondRangePlusMargin) {
  cv::Mat depth(480, 640, CV_32FC1);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) depth.at<float>(y, x) = 0.5f + 0.01f * static_cast<float>((x + 7 * y) % 300);
  depth.at<float>(0, 0) = 0.f;
  cv::Mat expected = depth.clone();
  SonarFilterParams params;  // margin 0.1
  const double cutoff = sonar_cutoff_m(1.5, 0.0, params);
  EXPECT_DOUBLE_EQ(cutoff, 1.6);
  int beyond = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x)
      if (expected.at<float>(y, x) > 1.6f) {
        expected.at<float>(y, x) = 0.f;
        ++beyond;
      }
  EXPECT_EQ(apply_sonar_filter(depth, cutoff), beyond);
  EXPECT_EQ(cv::norm(depth, expected, cv::NORM_INF), 0.0);
  EXPECT_GT(beyond, 0);
}

TEST(SonarFilter, AngledMarginGrowsWithTheSpeckleOffset) {
  SonarFilterParams params;
  params.angle_gain = 1.0;
  EXPECT_DOUBLE_EQ(sonar_cutoff_m(2.0, 0.0, params), 2.1);
  EXPECT_DOUBLE_EQ(sonar_cutoff_m(2.0, -0.25, params), 2.1 + 0.5);
}

TEST(SonarFilter, MissingInvalidStaleAndDisabledReadingsAreNotUsed) {
  SonarFilterParams params;
  params.max_age_s = 0.2;
  const int64_t frame = 10'000'000'000;
  EXPECT_EQ(assess_sonar(std::nullopt, frame, params), SonarStatus::kMissing);
  EXPECT_EQ(assess_sonar(sonar_at(1.5, frame - 50'000'000), frame, params), SonarStatus::kUsed);
  EXPECT_EQ(assess_sonar(sonar_at(1.5, frame - 250'000'000), frame, params), SonarStatus::kStale);
  EXPECT_EQ(assess_sonar(sonar_at(std::nan(""), frame), frame, params), SonarStatus::kInvalid);
  EXPECT_EQ(assess_sonar(sonar_at(std::numeric_limits<double>::infinity(), frame), frame, params),
            SonarStatus::kInvalid);
  EXPECT_EQ(assess_sonar(sonar_at(0.05, frame), frame, params), SonarStatus::kInvalid);  // below min_range
  EXPECT_EQ(assess_sonar(sonar_at(6.45, frame), frame, params), SonarStatus::kInvalid);  // max = no echo
  EXPECT_EQ(assess_sonar(sonar_at(-1.0, frame), frame, params), SonarStatus::kInvalid);
  params.enabled = false;
  EXPECT_EQ(assess_sonar(sonar_at(1.5, frame), frame, params), SonarStatus::kDisabled);
}

}  // namespace
}  // namespace glassfuse::test
