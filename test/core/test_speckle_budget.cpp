// A speckle between manifestation bands: office partitions carry frosted bands across the glass,
// and every position along a band, and every scale of the bank, gives a disk/ring pair. Those pairs
// must neither hide the speckle beside them (a large kernel's reach) nor spend the verification
// budget before it is measured (partition_with_bands: frames 0-12 of the approach lost this way).
#include <gtest/gtest.h>

#include "core/frame_sequence.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/roi.hpp"
#include "glassfuse/speckle_scales.hpp"

namespace glassfuse {
namespace {

using namespace glassfuse::test;

constexpr float kPartitionM = 2.44f;

// A module of a partition at 2.44 m as the ToF sees it through the sonar filter: 4 cm frames left
// and right (10 px), two frosted bands 10 cm tall (25 px) across the glass, nothing behind in range,
// and the speckle of the law's size between the bands, above the centre (the camera looks a little
// down at the mirror point).
cv::Mat banded_module(const PipelineParameters& params, bool with_speckle) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.f));
  depth(cv::Rect(145, 0, 10, 480)).setTo(kPartitionM);
  depth(cv::Rect(452, 0, 10, 480)).setTo(kPartitionM);
  depth(cv::Rect(155, 101, 297, 25)).setTo(kPartitionM);
  depth(cv::Rect(155, 225, 297, 25)).setTo(kPartitionM);
  if (with_speckle) {
    const float radius = static_cast<float>(expected_speckle_radius_px(params.speckle, kPartitionM));
    draw_speckle(depth, {312.f, 180.f}, radius, kPartitionM);
  }
  return depth;
}

class SpeckleBetweenBands : public ::testing::TestWithParam<const char*> {};

TEST_P(SpeckleBetweenBands, IsConfirmedThoughTheBandsGiveMorePairsThanTheBudget) {
  PipelineParameters params = make_preset("preset3");
  ASSERT_TRUE(parse_scale_mode(GetParam(), params.speckle.scale_mode));

  // The premise: the bands alone give more pairs than the 16 blobs a frame once measured.
  const cv::Mat bands = banded_module(params, false);
  ScaledSpeckleDetector detector(params.speckle);
  const auto& pairs = detector.detect(valid_of(bands), speckle_roi(bands.size(), vga_intrinsics(), params.roi), kPartitionM);
  ASSERT_GT(pairs.size(), 16u) << "the bands give few pairs: the test proves nothing";
  Pipeline bands_only(params);
  EXPECT_TRUE(process_frames(bands_only, bands, 2, kPartitionM).detections.empty()) << "a band is no speckle";

  // The control: with the 16 blobs a frame once measured, the bands' pairs use them all up.
  PipelineParameters sixteen = params;
  sixteen.speckle.max_candidates = 16;
  Pipeline old_budget(sixteen);
  EXPECT_TRUE(process_frames(old_budget, banded_module(params, true), 2, kPartitionM).detections.empty())
      << "16 blobs reach the speckle too: the budget is not what this test shows";

  Pipeline pipeline(params);
  const PipelineResult& r = process_frames(pipeline, banded_module(params, true), 2, kPartitionM);
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_NEAR(r.detections[0].pixel.x, 312.f, 3.f);
  EXPECT_NEAR(r.detections[0].pixel.y, 180.f, 3.f);
  EXPECT_NEAR(r.detections[0].depth_m, kPartitionM, 0.01);
  // The glass between the bands is filled; the bands themselves keep their returns.
  EXPECT_EQ(r.mask.at<uint8_t>(160, 312), 255);
  EXPECT_EQ(r.mask.at<uint8_t>(110, 312), 0);
}

INSTANTIATE_TEST_SUITE_P(ScaleModes, SpeckleBetweenBands, ::testing::Values("sonar", "multi"),
                         [](const auto& info) { return std::string(info.param); });

TEST(SpeckleBudget, PairsOnOneSpeckleAreMeasuredOnce) {
  // A cored speckle (radius 40, core 24, as at 0.5 m): the small scales fit on its rim many times
  // over. They are one blob: measured once, however many pairs fall inside it, so one record of
  // the budget (the budget counts records).
  PipelineParameters params = make_preset("preset3");
  params.speckle.scale_mode = ScaleMode::kMulti;
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.f));
  draw_speckle(depth, {320.f, 240.f}, 40.f, 0.5f, 24.f);
  Pipeline pipeline(params);
  const PipelineResult& r = process_frames(pipeline, depth, 2, 0.5);
  ASSERT_EQ(r.detections.size(), 1u);
  int on_the_speckle = 0;  // records of pairs on the speckle or its rim, whatever their blob
  for (const auto& c : r.candidates) {
    if (cv::norm(c.pixel - cv::Point2f(320.f, 240.f)) <= 45.0) ++on_the_speckle;
  }
  EXPECT_EQ(on_the_speckle, 1);
}

}  // namespace
}  // namespace glassfuse
