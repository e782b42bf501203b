// A speckle is an island: the mirrored illuminator floats in empty space, so its returns end
// inside the patch it is measured in. The top of a thin pole, a banner or a band on the glass is
// clipped round by the patch (a 5 cm pole's top at 1.07 m: C 0.51-0.76, isolated, the law's
// size), and before this check filled a whole frame of open air with a phantom pane.
#include <gtest/gtest.h>

#include "core/frame_sequence.hpp"
#include "core/synthetic.hpp"
#include "glassfuse/circularity.hpp"
#include "glassfuse/pipeline.hpp"

namespace glassfuse {
namespace {

using namespace glassfuse::test;

constexpr float kPoleM = 1.07f;

// Nothing in range but a 5 cm pole (28 px at 1.07 m) whose top is at row `top_v`, running down out
// of the image: a sign post in a hall whose walls are beyond the ToF.
cv::Mat pole_from(int top_v, int x = 311) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.f));
  depth(cv::Rect(x, top_v, 28, 480 - top_v)).setTo(kPoleM);
  return depth;
}

TEST(SpeckleIsland, APolesTopRunsOutOfItsPatchAnIsolatedDiskDoesNot) {
  CircularityCheck check;
  check.set_measure_refused_blobs(true);  // the pole's top's roundness too
  const SpeckleBlob top = check.measure(pole_from(361), {325.5f, 385.5f}, 48, 2);
  ASSERT_TRUE(top.found);
  EXPECT_GT(top.circularity, 0.5f) << "clipped by the patch, the pole's top is round enough to pass";
  EXPECT_TRUE(top.runs_out_of_patch);

  cv::Mat disk(480, 640, CV_32FC1, cv::Scalar(0.f));
  draw_speckle(disk, {325.f, 385.f}, 20.f, kPoleM);
  const SpeckleBlob island = check.measure(disk, {325.5f, 385.5f}, 48, 2);
  ASSERT_TRUE(island.found);
  EXPECT_FALSE(island.runs_out_of_patch);

  // Clipped by the image's own edge (the patch reaches past it): the sensor cut it, nothing joins it.
  cv::Mat at_edge(480, 640, CV_32FC1, cv::Scalar(0.f));
  draw_speckle(at_edge, {325.f, 470.f}, 20.f, kPoleM);
  const SpeckleBlob clipped = check.measure(at_edge, {325.5f, 465.5f}, 48, 2);
  ASSERT_TRUE(clipped.found);
  EXPECT_FALSE(clipped.runs_out_of_patch);
}

TEST(SpeckleIsland, APolesTopInOpenAirIsNoPaneButASpeckleThereIs) {
  // The control: a speckle of the law's size at the pole top's place and depth, no echo, is found
  // and fills the open air around it (as a pane seen through a gap would be).
  const PipelineParameters params = make_preset("preset3");
  cv::Mat speckle(480, 640, CV_32FC1, cv::Scalar(0.f));
  const float radius = static_cast<float>(expected_speckle_radius_px(params.speckle, kPoleM));
  draw_speckle(speckle, {325.f, 370.f}, radius, kPoleM);
  Pipeline control(params);
  const PipelineResult& found = process_frames(control, speckle, 3, kNoEchoM);
  ASSERT_EQ(found.detections.size(), 1u) << "the speckle is not found: the test proves nothing";

  // The pole's top 130 px below the centre (found by r_B 32, C 0.60 in its patch: round enough).
  Pipeline pipeline(params);
  pipeline.set_measure_refused_blobs(true);  // the refused blobs' roundness, below
  const PipelineResult& r = process_frames(pipeline, pole_from(370), 3, kNoEchoM);
  EXPECT_TRUE(r.detections.empty());
  EXPECT_EQ(cv::countNonZero(r.mask), 0);
  ASSERT_GT(count_outcomes(r, CandidateOutcome::kNotIsland), 0);
  for (const auto& c : r.candidates) {
    if (c.outcome == CandidateOutcome::kNotIsland) {
      EXPECT_GE(c.blob.circularity, params.circularity.threshold);
    }
  }
}

TEST(SpeckleIsland, ABannerAcrossThePatchIsNoPane) {
  // A 1.2 x 0.12 m banner at 2.0 m (361 x 36 px) hung in open air across the ROI.
  cv::Mat banner(480, 640, CV_32FC1, cv::Scalar(0.f));
  banner(cv::Rect(140, 222, 361, 36)).setTo(2.0f);
  Pipeline pipeline(make_preset("preset3"));
  const PipelineResult& r = process_frames(pipeline, banner, 3, kNoEchoM);
  EXPECT_TRUE(r.detections.empty());
  EXPECT_EQ(cv::countNonZero(r.mask), 0);
  EXPECT_GT(count_outcomes(r, CandidateOutcome::kNotIsland), 0);
}

TEST(SpeckleIsland, RefusingBeforeTracingChangesNoOutcome) {
  // A framed pane with its speckle (the frame's bars give many candidates that run out of their
  // patches), the pole and the banner: every candidate's fate and the masks are the same whether
  // the refused blobs are measured in full or not, and the quick refusal was taken.
  cv::Mat pane = framed_pane({170, 110, 300, 260});
  draw_speckle(pane, {322.f, 241.f}, 13.f, 2.0f);
  cv::Mat banner(480, 640, CV_32FC1, cv::Scalar(0.f));
  banner(cv::Rect(140, 222, 361, 36)).setTo(2.0f);
  for (const cv::Mat& scene : {pane, pole_from(370), banner}) {
    for (const char* preset : {"preset1", "preset3"}) {
      Pipeline quick(make_preset(preset)), full(make_preset(preset));
      full.set_measure_refused_blobs(true);
      const PipelineResult& a = process_frames(quick, scene, 3, 2.0);
      const PipelineResult& b = process_frames(full, scene, 3, 2.0);
      ASSERT_EQ(a.candidates.size(), b.candidates.size()) << preset;
      int refused_quickly = 0;
      for (size_t i = 0; i < a.candidates.size(); ++i) {
        EXPECT_EQ(a.candidates[i].outcome, b.candidates[i].outcome) << preset << ", candidate " << i;
        EXPECT_EQ(a.candidates[i].pixel, b.candidates[i].pixel);
        refused_quickly += a.candidates[i].blob.outline_measured ? 0 : 1;
        EXPECT_TRUE(b.candidates[i].blob.outline_measured);
      }
      EXPECT_EQ(a.detections.size(), b.detections.size());
      EXPECT_EQ(cv::countNonZero(a.mask != b.mask), 0);
      EXPECT_GT(refused_quickly, 0) << preset << ": the quick refusal was never taken, the test proves nothing";
    }
  }
}

}  // namespace
}  // namespace glassfuse
