// Stage 4a (speckle_size.hpp): a speckle's size follows its own distance. Without a sonar range
// (no echo: open space) the whole kernel bank is scored, and a post seen against open air is a
// blob of returns floating in empty space, as a speckle is, but far larger than one at its depth.
#include <gtest/gtest.h>

#include <cmath>

#include "core/frame_sequence.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/speckle_size.hpp"

namespace glassfuse {
namespace {

using namespace glassfuse::test;

constexpr float kPostsM = 3.4f;

// Two posts 0.25 m wide and 0.6 m tall (bollards, a column's stub above a parapet) 3.4 m away,
// 1.9 m apart, nothing else in range: 44 x 105 px blobs, as round as a speckle (C 0.65).
cv::Mat posts() {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.f));
  const auto px = [](double metres, double f) { return static_cast<int>(metres * f / kPostsM); };
  for (int x : {150, 470}) depth(cv::Rect(x, 188, px(0.25, vga_intrinsics().fx), px(0.6, vga_intrinsics().fy))).setTo(kPostsM);
  return depth;
}

TEST(SpeckleSize, PostAgainstOpenAirIsNotASpeckle) {
  const cv::Mat depth = posts();
  // `multi` scores the same bank and skips the size check (calibrate-speckle's mode): the posts
  // pass every other check, and the pipeline fills the open air around them.
  PipelineParameters multi = make_preset("preset3");
  multi.speckle.scale_mode = ScaleMode::kMulti;
  Pipeline unchecked(multi);
  const PipelineResult& filled = process_frames(unchecked, depth, 3, kNoEchoM);
  EXPECT_EQ(filled.sonar, SonarStatus::kInvalid);
  ASSERT_FALSE(filled.detections.empty()) << "the posts no longer pass the other checks: the test proves nothing";
  EXPECT_GT(cv::countNonZero(filled.mask), 50000);

  Pipeline checked(make_preset("preset3"));  // `sonar` mode, the default
  const PipelineResult& r = process_frames(checked, depth, 3, kNoEchoM);
  EXPECT_TRUE(r.detections.empty());
  EXPECT_EQ(cv::countNonZero(r.mask), 0);
  EXPECT_GT(count_outcomes(r, CandidateOutcome::kWrongSize), 0);
  for (const auto& c : r.candidates) {
    if (c.outcome != CandidateOutcome::kWrongSize) continue;
    const SpeckleParams& law = checked.parameters().speckle;
    const double reach = law.radius_tolerance * std::pow(2.0, 1.0 / law.scales_per_octave);
    EXPECT_GT(speckle_radius_px(c.blob), expected_speckle_radius_px(law, kPostsM) * reach);
  }
}

TEST(SpeckleSize, SpeckleOfItsDistancesSizeIsKeptWithoutASonarRange) {
  // A pane 3.4 m away seen through an opening in a wall, its speckle the law's size there; no echo.
  const PipelineParameters params = make_preset("preset3");
  const cv::Rect pane(170, 90, 300, 300);
  cv::Mat depth = framed_pane(pane, kPostsM);
  const float radius = static_cast<float>(expected_speckle_radius_px(params.speckle, kPostsM));
  draw_speckle(depth, {320.f, 240.f}, radius, kPostsM);
  Pipeline pipeline(params);
  const PipelineResult& r = process_frames(pipeline, depth, 3, kNoEchoM);
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_LT(cv::norm(r.detections[0].pixel - cv::Point2f(320.f, 240.f)), 3.0);
  // 2.5 times the law's size at the same depth (beyond its 2.0x reach), the same blob is refused.
  cv::Mat twice = framed_pane(pane, kPostsM);
  draw_speckle(twice, {320.f, 240.f}, 2.5f * radius, kPostsM);
  Pipeline other(params);
  const PipelineResult& big = process_frames(other, twice, 3, kNoEchoM);
  EXPECT_TRUE(big.detections.empty());
  EXPECT_GT(count_outcomes(big, CandidateOutcome::kWrongSize), 0);
}

TEST(SpeckleSize, CoredSpeckleCloseUpIsKept) {
  // 0.7 m from the pane: the law's R is 39 px and the core is saturated (no returns) over half of
  // it. The blob's area counts the core (its outer contour), so its radius is the law's.
  constexpr float kPaneM = 0.7f;
  const PipelineParameters params = make_preset("preset3");
  const float radius = static_cast<float>(expected_speckle_radius_px(params.speckle, kPaneM));
  cv::Mat depth = framed_pane(cv::Rect(60, 20, 520, 440), kPaneM);
  draw_speckle(depth, {320.f, 240.f}, radius, kPaneM, 0.5f * radius);
  for (const auto& sonar : {std::optional<double>(kPaneM), std::optional<double>()}) {
    Pipeline pipeline(params);
    SonarReading reading = sonar_at(sonar.value_or(kNoEchoM), 0);
    pipeline.process(frame_of(depth, 0), reading);
    reading.stamp_ns = kFramePeriodNs;
    const PipelineResult& r = pipeline.process(frame_of(depth, kFramePeriodNs), reading);
    ASSERT_EQ(r.detections.size(), 1u) << (sonar ? "with" : "without") << " a sonar range";
    EXPECT_LT(cv::norm(r.detections[0].pixel - cv::Point2f(320.f, 240.f)), 3.0);
  }
}

// The size check's reach on both sides: within radius_tolerance x one bank step (2.0x) of R(d).
// A speckle half the law's size (a pane farther than the sonar says, a dimmer illuminator) is kept
// just inside; a speckle clipped to half its disk (sqrt(1/2) of the radius) is kept well inside.
TEST(SpeckleSize, KeepsHalfToTwiceTheLawsRadiusAndOnlyInSonarMode) {
  const PipelineParameters params = make_preset("preset3");
  const SpeckleParams& law = params.speckle;
  const double reach = law.radius_tolerance * std::pow(2.0, 1.0 / law.scales_per_octave);
  ASSERT_NEAR(reach, 2.0, 0.05);
  const auto blob_of = [&](double depth_m, double radius_px) {
    SpeckleBlob blob;
    blob.centroid = {static_cast<float>(vga_intrinsics().cx), static_cast<float>(vga_intrinsics().cy)};
    blob.depth_m = static_cast<float>(depth_m);
    blob.area_px = static_cast<float>(M_PI * radius_px * radius_px);
    return blob;
  };
  for (double d : {0.6, 1.3, 2.5, 3.8}) {
    const double r = expected_speckle_radius_px(law, d);
    EXPECT_TRUE(speckle_size_follows_law(blob_of(d, r), vga_intrinsics(), law)) << d;
    EXPECT_TRUE(speckle_size_follows_law(blob_of(d, r * std::sqrt(0.5)), vga_intrinsics(), law)) << d;
    EXPECT_TRUE(speckle_size_follows_law(blob_of(d, r / reach * 1.05), vga_intrinsics(), law)) << d;
    EXPECT_FALSE(speckle_size_follows_law(blob_of(d, r / reach * 0.95), vga_intrinsics(), law)) << d;
    EXPECT_TRUE(speckle_size_follows_law(blob_of(d, r * reach * 0.95), vga_intrinsics(), law)) << d;
    EXPECT_FALSE(speckle_size_follows_law(blob_of(d, r * reach * 1.05), vga_intrinsics(), law)) << d;
  }
  SpeckleParams fixed = law, multi = law;
  fixed.scale_mode = ScaleMode::kFixed;
  multi.scale_mode = ScaleMode::kMulti;
  const SpeckleBlob huge = blob_of(1.3, 5.0 * expected_speckle_radius_px(law, 1.3));
  EXPECT_FALSE(speckle_size_follows_law(huge, vga_intrinsics(), law));
  EXPECT_TRUE(speckle_size_follows_law(huge, vga_intrinsics(), fixed));
  EXPECT_TRUE(speckle_size_follows_law(huge, vga_intrinsics(), multi));
}

TEST(SpeckleSize, DistanceAndRadiusAreTheCalibrationsMeasures) {
  SpeckleBlob blob;
  blob.centroid = {319.5f, 239.5f};  // on the axis: the depth is the distance
  blob.depth_m = 2.0f;
  blob.area_px = static_cast<float>(M_PI * 100.0);
  EXPECT_NEAR(speckle_distance_m(blob, vga_intrinsics()), 2.0, 1e-6);
  EXPECT_NEAR(speckle_radius_px(blob), 10.0, 1e-4);
  blob.centroid.x += static_cast<float>(vga_intrinsics().fx);  // 45 deg off the axis
  EXPECT_NEAR(speckle_distance_m(blob, vga_intrinsics()), 2.0 * std::sqrt(2.0), 1e-5);
}

}  // namespace
}  // namespace glassfuse
