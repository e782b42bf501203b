// Saturated cores and halos (issue 25): a speckle whose middle saturated, found with and without
// the amplitude image; a hole that is not a pane's core; a halo that joins the pane's frame.
#include <gtest/gtest.h>

#include "core/frame_sequence.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/speckle_cores.hpp"
#include "glassfuse/speckle_scales.hpp"

namespace glassfuse::test {
namespace {

const cv::Point2f kCentre(322.f, 238.f);

// A pane seen at `d` metres that fills the image (open space behind it, filtered out by the sonar),
// with a speckle of radius R (the default law's at d) whose inner `core_share` of the radius
// saturated: no depth there.
cv::Mat cored_speckle(double d, double core_share) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.f));
  const double radius = expected_speckle_radius_px(SpeckleParams{}, d);
  draw_speckle(depth, kCentre, static_cast<float>(radius), static_cast<float>(d), static_cast<float>(core_share * radius));
  return depth;
}

// The amplitude image a driver would publish beside it: full scale in the core, a falling halo.
cv::Mat amplitude_of(const cv::Mat& depth, double core_radius) {
  cv::Mat amplitude(depth.size(), CV_16UC1, cv::Scalar(0));
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const double r = std::hypot(x - kCentre.x, y - kCentre.y);
      if (core_radius > 0 && r <= core_radius) amplitude.at<uint16_t>(y, x) = 65535;
      else if (depth.at<float>(y, x) > 0.f) amplitude.at<uint16_t>(y, x) = 20000;
    }
  }
  return amplitude;
}

const PipelineResult& fly(Pipeline& pipeline, const cv::Mat& depth, const cv::Mat& amplitude, double sonar_m, int frames = 3) {
  for (int i = 0; i + 1 < frames; ++i) {
    DepthFrameView f = frame_of(depth, i * kFramePeriodNs);
    f.amplitude = amplitude;
    pipeline.process(f, sonar_at(sonar_m, i * kFramePeriodNs));
  }
  const int64_t last = (frames - 1) * kFramePeriodNs;
  DepthFrameView f = frame_of(depth, last);
  f.amplitude = amplitude;
  return pipeline.process(f, sonar_at(sonar_m, last));
}

bool confirmed_near(const PipelineResult& r, cv::Point2f where, float within = 6.f) {
  for (const auto& d : r.detections) {
    if (d.source == DetectionSource::kSpeckle && std::hypot(d.pixel.x - where.x, d.pixel.y - where.y) <= within) return true;
  }
  return false;
}

TEST(SpeckleCores, NinetyPercentCoredSpeckleAtHalfAMetreIsConfirmedFromDepthAlone) {
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, cv::Mat(), 0.5);
  EXPECT_EQ(r.amplitude, AmplitudeStatus::kAbsent);
  EXPECT_GT(r.core_pixels, 0);
  EXPECT_TRUE(confirmed_near(r, kCentre));
  ASSERT_FALSE(r.detections.empty());
  EXPECT_NEAR(r.detections.front().depth_m, 0.5, 0.01);
}

TEST(SpeckleCores, WithoutTheCoreStageTheNinetyPercentCoredSpeckleIsMissed) {
  // The control: the detector's kernels see a thin ring, not a disk.
  PipelineParameters params;
  params.cores.enabled = false;
  Pipeline pipeline(params);
  const PipelineResult& r = fly(pipeline, cored_speckle(0.5, 0.9), cv::Mat(), 0.5);
  EXPECT_FALSE(confirmed_near(r, kCentre));
}

TEST(SpeckleCores, NinetyPercentCoredSpeckleIsConfirmedFromTheAmplitudeImage) {
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  const double radius = expected_speckle_radius_px(SpeckleParams{}, 0.5);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, amplitude_of(depth, 0.9 * radius), 0.5);
  EXPECT_EQ(r.amplitude, AmplitudeStatus::kUsed);
  EXPECT_GT(r.core_pixels, 0);
  EXPECT_TRUE(confirmed_near(r, kCentre));
}

TEST(SpeckleCores, AmplitudeShowingNoSaturationLeavesTheHoleAHole) {
  // Saturation tells a core from a hole: with an amplitude image that says the middle returned
  // nothing (no saturation), it is not put back, whatever the geometry.
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, amplitude_of(depth, 0.0), 0.5);
  EXPECT_EQ(r.amplitude, AmplitudeStatus::kUsed);
  EXPECT_EQ(r.core_pixels, 0);
  EXPECT_FALSE(confirmed_near(r, kCentre));
}

TEST(SpeckleCores, RingAroundAHoleNotAtTheSonarRangeIsNoCore) {
  // A pipe's end or a lamp's shade 0.5 m away while the sonar hears a pane at 1.2 m.
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, cv::Mat(), 1.2);
  EXPECT_EQ(r.core_pixels, 0);
  EXPECT_FALSE(confirmed_near(r, kCentre));
}

TEST(SpeckleCores, WithoutASonarRangeDepthAloneFillsNoHole) {
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, cv::Mat(), kNoEchoM);
  EXPECT_EQ(r.core_pixels, 0);
}

TEST(SpeckleCores, AmplitudeOfTheWrongSizeOrTypeIsRefusedAndTheFrameIsProcessedFromDepth) {
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  Pipeline pipeline;
  const PipelineResult& small = fly(pipeline, depth, cv::Mat(240, 320, CV_16UC1, cv::Scalar(65535)), 0.5);
  EXPECT_EQ(small.amplitude, AmplitudeStatus::kWrongSize);
  EXPECT_TRUE(confirmed_near(small, kCentre));  // from depth alone: the hole at the sonar's range
  pipeline.reset();
  const PipelineResult& typed = fly(pipeline, depth, cv::Mat(480, 640, CV_32FC1, cv::Scalar(1.f)), 0.5);
  EXPECT_EQ(typed.amplitude, AmplitudeStatus::kWrongType);
  EXPECT_TRUE(confirmed_near(typed, kCentre));
}

TEST(SpeckleCores, SpeckleWhoseHaloTouchesThePaneFrameIsConfirmed) {
  // A halo 3x the law's radius at 0.8 m, its inner half saturated, reaching a frame 8 px past its
  // rim: returns at the pane's depth join the frame, and the frame runs on out of any patch.
  const double d = 0.8;
  const double law = expected_speckle_radius_px(SpeckleParams{}, d);
  const double halo = 3.0 * law;
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.f));
  draw_speckle(depth, kCentre, static_cast<float>(halo), static_cast<float>(d), static_cast<float>(0.5 * halo));
  const int frame_x = static_cast<int>(kCentre.x + halo) + 8;
  depth(cv::Rect(frame_x, 0, 30, 480)).setTo(static_cast<float>(d));
  // The halo's outer ring spills onto the frame: returns in the gap between them.
  depth(cv::Rect(static_cast<int>(kCentre.x + halo) - 2, static_cast<int>(kCentre.y) - 20, 12, 40)).setTo(static_cast<float>(d));
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, cv::Mat(), d);
  EXPECT_TRUE(confirmed_near(r, kCentre));
  PipelineParameters without;
  without.cores.enabled = false;
  Pipeline control(without);
  EXPECT_FALSE(confirmed_near(fly(control, depth, cv::Mat(), d), kCentre));
}

TEST(SpeckleCores, HoleLargerThanTheSpeckleIsNoCore) {
  // An open window's frame at the sonar's range: the hole it encloses is far larger than any
  // speckle at that range, so it is no core and nothing is confirmed in it.
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.f));
  const float d = 1.5f;
  depth(cv::Rect(170, 90, 300, 300)).setTo(d);
  depth(cv::Rect(190, 110, 260, 260)).setTo(0.f);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, cv::Mat(), d);
  EXPECT_EQ(r.core_pixels, 0);
  EXPECT_TRUE(r.detections.empty());
}

}  // namespace
}  // namespace glassfuse::test
