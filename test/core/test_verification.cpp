// Circularity and empty-space checks.
#include <gtest/gtest.h>

#include "glassfuse/circularity.hpp"
#include "glassfuse/empty_space.hpp"
#include "synthetic.hpp"

namespace glassfuse::test {
namespace {

TEST(Circularity, RoundSpeckleWithSaturatedCorePasses) {
  cv::Mat depth = framed_pane(cv::Rect(100, 60, 440, 360));
  draw_speckle(depth, {320.f, 240.f}, 16.f, 2.0f, 6.f);
  CircularityCheck check;
  const SpeckleBlob blob = check.measure(depth, {320.f, 240.f});  // the candidate sits in the empty core
  ASSERT_TRUE(blob.found);
  EXPECT_GT(blob.circularity, 0.8f);
  EXPECT_TRUE(check.passes(blob));
  EXPECT_NEAR(blob.centroid.x, 320.f, 0.5f);
  EXPECT_NEAR(blob.centroid.y, 240.f, 0.5f);
  EXPECT_FLOAT_EQ(blob.depth_m, 2.0f);
  EXPECT_EQ(blob.bbox, cv::Rect(304, 224, 33, 33));
}

TEST(Circularity, ElongatedBlobIsRejected) {
  cv::Mat depth = framed_pane(cv::Rect(100, 60, 440, 360));
  depth(cv::Rect(290, 236, 60, 8)).setTo(2.0f);  // 60 x 8: C = 4 pi 480 / 136^2 ~ 0.33
  CircularityCheck check;
  const SpeckleBlob blob = check.measure(depth, {320.f, 240.f});
  ASSERT_TRUE(blob.found);
  EXPECT_LT(blob.circularity, 0.4f);
  EXPECT_FALSE(check.passes(blob));
}

TEST(Circularity, ThresholdIsTheParameter) {
  cv::Mat depth = framed_pane(cv::Rect(100, 60, 440, 360));
  depth(cv::Rect(300, 230, 40, 20)).setTo(2.0f);  // C ~ 0.66 (pixel contour)
  CircularityParams lenient;
  lenient.threshold = 0.5;
  CircularityParams strict;
  strict.threshold = 0.7;
  CircularityCheck a(lenient), b(strict);
  const SpeckleBlob blob = a.measure(depth, {320.f, 240.f});
  EXPECT_GT(blob.circularity, 0.5f);
  EXPECT_LT(blob.circularity, 0.7f);
  EXPECT_TRUE(a.passes(blob));
  EXPECT_FALSE(b.passes(b.measure(depth, {320.f, 240.f})));
}

TEST(Circularity, NoReturnNearTheCandidateMeansNoBlob) {
  const cv::Mat depth = framed_pane(cv::Rect(100, 60, 440, 360));
  CircularityCheck check;
  EXPECT_FALSE(check.measure(depth, {320.f, 240.f}).found);
}

TEST(EmptySpace, IsolatedSpeckleInEmptyPanePasses) {
  cv::Mat depth = framed_pane(cv::Rect(100, 60, 440, 360));
  draw_speckle(depth, {320.f, 240.f}, 16.f, 2.0f);
  EmptySpaceCheck check;
  check.prepare(valid_of(depth));
  const double ratio = check.filled_ratio(cv::Rect(304, 224, 33, 33));
  EXPECT_LT(ratio, 0.01);
  EXPECT_TRUE(check.passes(ratio));
}

TEST(EmptySpace, BlobWithValidDepthAroundItIsRejected) {
  // The same blob on a cluttered background: the 8 rectangles are full.
  cv::Mat depth = framed_pane(cv::Rect(100, 60, 440, 360));
  depth(cv::Rect(250, 170, 140, 140)).setTo(3.0f);
  draw_speckle(depth, {320.f, 240.f}, 16.f, 2.0f);
  EmptySpaceCheck check;
  check.prepare(valid_of(depth));
  const double ratio = check.filled_ratio(cv::Rect(304, 224, 33, 33));
  EXPECT_NEAR(ratio, 1.0, 1e-9);
  EXPECT_FALSE(check.passes(ratio));
}

TEST(EmptySpace, RatioCountsExactlyTheEightRectangles) {
  // Fill only the right-hand neighbour cell: 1 of 8 equal cells -> ratio 1/8.
  cv::Mat valid(480, 640, CV_8UC1, cv::Scalar(0));
  const cv::Rect bbox(300, 200, 20, 20);
  EmptySpaceParams params;
  params.gap_px = 0;
  valid(cv::Rect(320, 200, 20, 20)).setTo(1);
  valid(bbox).setTo(1);  // the speckle itself is not counted
  EmptySpaceCheck check(params);
  check.prepare(valid);
  EXPECT_DOUBLE_EQ(check.filled_ratio(bbox), 1.0 / 8.0);
  EmptySpaceParams strict = params;
  strict.threshold = 0.07;
  EXPECT_FALSE(EmptySpaceCheck(strict).passes(1.0 / 8.0));
  EXPECT_TRUE(EmptySpaceCheck(params).passes(1.0 / 8.0));  // preset 3: 0.3
}

}  // namespace
}  // namespace glassfuse::test
