// The whole pipeline on hand-made frames, and its handling of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "glassfuse/errors.hpp"
#include "glassfuse/pipeline.hpp"
#include "synthetic.hpp"

namespace glassfuse::test {
namespace {

const cv::Rect kPane(100, 60, 440, 360);

double iou(const cv::Mat& mask, const cv::Rect& truth) {
  cv::Mat gt(mask.size(), CV_8UC1, cv::Scalar(0));
  gt(truth).setTo(255);
  const double inter = cv::countNonZero(mask & gt), uni = cv::countNonZero(mask | gt);
  return uni > 0 ? inter / uni : 0;
}

// The paper's temporal check alone: no confirmation by the sonar's agreement.
PipelineParameters temporal_check_only() {
  PipelineParameters params;
  params.tracker.sonar_agreement_m = 0;
  return params;
}

TEST(Pipeline, ConfirmsTheSpeckleOnTheSecondFrameAndFillsThePane) {
  cv::Mat depth = framed_pane(kPane, 2.0f);
  draw_speckle(depth, {330.f, 230.f}, 16.f, 2.0f, 5.f);
  Pipeline pipeline(temporal_check_only());  // preset 3, required_count 1
  const auto& first = pipeline.process(frame_of(depth, 0), sonar_at(2.0, 0));
  EXPECT_EQ(first.sonar, SonarStatus::kUsed);
  EXPECT_TRUE(first.detections.empty()) << "one hit does not exceed required_count 1";
  ASSERT_FALSE(first.candidates.empty());
  EXPECT_EQ(first.candidates.front().outcome, CandidateOutcome::kTentative);
  EXPECT_EQ(cv::countNonZero(first.mask), 0);

  const auto& second = pipeline.process(frame_of(depth, kFramePeriodNs), sonar_at(2.0, kFramePeriodNs));
  ASSERT_EQ(second.detections.size(), 1u);
  const GlassDetection& d = second.detections.front();
  EXPECT_NEAR(d.pixel.x, 330.f, 1.f);
  EXPECT_NEAR(d.pixel.y, 230.f, 1.f);
  EXPECT_FLOAT_EQ(d.depth_m, 2.0f);
  EXPECT_EQ(d.hits, 2u);
  EXPECT_EQ(d.region, kPane);
  EXPECT_GT(iou(second.mask, kPane), 0.999);
  // The pane's depth is filled in (plane mode), the wall is untouched.
  const auto& k = vga_intrinsics();
  const double xs = (d.pixel.x - k.cx) / k.fx, ys = (d.pixel.y - k.cy) / k.fy;
  const double x = (120 - k.cx) / k.fx, y = (100 - k.cy) / k.fy;
  EXPECT_NEAR(second.fused.at<float>(100, 120), 2.0 * (1 + xs * xs + ys * ys) / (1 + xs * x + ys * y), 1e-4);
  EXPECT_FLOAT_EQ(second.fused.at<float>(10, 10), 2.0f);
}

// A blooming speckle's scattered light: sparse returns across the pane at the speckle's own range
// (a sphere about the camera); a box held 0.5 m in front of the pane inside it, and a solid band
// on the pane's plane that does not reach the frame (a manifestation band): neither is glass.
TEST(Pipeline, ReturnsEnclosedOnThePaneOrAtTheSpecklesRangeAreGlassAndOthersAreNot) {
  const auto& k = vga_intrinsics();
  const cv::Point2f speckle(330.f, 230.f);
  auto ray_norm = [&](double x, double y) { return std::hypot((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0); };
  const double speckle_range = 2.0 * ray_norm(speckle.x, speckle.y);
  cv::Mat depth = framed_pane(kPane, 2.0f);
  const cv::Rect box(160, 300, 24, 24);
  const cv::Rect band(kPane.x + 20, 380, kPane.width - 40, 10);
  auto is_halo = [&](int x, int y) {
    return std::hypot(x - speckle.x, y - speckle.y) >= 40 && !box.contains({x, y}) && !band.contains({x, y});
  };
  int halo = 0;
  for (int y = kPane.y + 3; y < kPane.br().y - 3; y += 7) {
    for (int x = kPane.x + 3; x < kPane.br().x - 3; x += 7) {
      if (!is_halo(x, y)) continue;
      depth.at<float>(y, x) = static_cast<float>(speckle_range / ray_norm(x, y));
      ++halo;
    }
  }
  depth(box).setTo(1.5f);
  const double xs = (speckle.x - k.cx) / k.fx, ys = (speckle.y - k.cy) / k.fy;
  for (int y = band.y; y < band.br().y; ++y) {
    for (int x = band.x; x < band.br().x; ++x) {
      const double on_plane = 2.0 * (1 + xs * xs + ys * ys) / (1 + xs * (x - k.cx) / k.fx + ys * (y - k.cy) / k.fy);
      depth.at<float>(y, x) = static_cast<float>(on_plane);
    }
  }
  draw_speckle(depth, speckle, 16.f, 2.0f, 5.f);
  cv::Mat truth(depth.size(), CV_8UC1, cv::Scalar(0));
  truth(kPane).setTo(255);
  truth(box).setTo(0);
  truth(band).setTo(0);

  for (const bool enclosed : {true, false}) {
    PipelineParameters params;
    params.reprojection.enclosed_returns = enclosed;
    Pipeline pipeline(params);
    const PipelineResult& r = pipeline.process(frame_of(depth, 0), sonar_at(2.0, 0));
    ASSERT_EQ(r.detections.size(), 1u) << enclosed;
    int halo_in_mask = 0;
    for (int y = kPane.y + 3; y < kPane.br().y - 3; y += 7) {
      for (int x = kPane.x + 3; x < kPane.br().x - 3; x += 7) {
        if (is_halo(x, y)) halo_in_mask += r.mask.at<uint8_t>(y, x) != 0;
      }
    }
    EXPECT_EQ(cv::countNonZero(r.mask(box)), 0) << "a box in front of the pane is not glass";
    // A solid band on the pane is a surface, not glass: at most its corners, where the 5x5
    // neighbourhood is less than half band, look sparse.
    EXPECT_LE(cv::countNonZero(r.mask(band)), 16);
    const cv::Mat outside = r.mask.clone();
    outside(kPane).setTo(0);
    EXPECT_EQ(cv::countNonZero(outside), 0) << "the frame and the wall are not glass";
    if (enclosed) {
      EXPECT_EQ(halo_in_mask, halo);
      EXPECT_LE(cv::countNonZero(r.mask ^ truth), 16);
    } else {
      EXPECT_EQ(halo_in_mask, 0) << "the paper fills empty pixels only";
      // The halo's returns, and a few rim pixels of the speckle outside its measured box.
      EXPECT_GE(cv::countNonZero(r.mask ^ truth), halo);
      EXPECT_LE(cv::countNonZero(r.mask ^ truth), halo + 8);
    }
  }
}

// A strong return's halo is solid next to it (a lens's scatter falls off with the distance): a
// dense ring at the speckle's range within reprojection.halo_radius_factor blob radii is glass; the
// same ring farther out is a surface at that range (a band, a sticker) and stays out.
TEST(Pipeline, ADenseHaloNextToTheSpeckleIsGlassAndTheSameRingFartherOutIsNot) {
  const auto& k = vga_intrinsics();
  const cv::Point2f speckle(330.f, 230.f);
  auto ray_norm = [&](double x, double y) { return std::hypot((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0); };
  const double speckle_range = 2.0 * ray_norm(speckle.x, speckle.y);
  auto ring_at = [&](double inner, double outer) {
    cv::Mat depth = framed_pane(kPane, 2.0f);
    cv::Mat ring(depth.size(), CV_8UC1, cv::Scalar(0));
    for (int y = kPane.y; y < kPane.br().y; ++y) {
      for (int x = kPane.x; x < kPane.br().x; ++x) {
        const double r = std::hypot(x - speckle.x, y - speckle.y);
        // 70 % of the pixels return, in diagonal streaks: a solid halo by the sparse rule (5x5 fill
        // 0.7 > 0.5), with the gaps through which the empty region holding the speckle reaches on.
        if (r < inner || r >= outer || (x + 2 * y) % 10 >= 7) continue;
        depth.at<float>(y, x) = static_cast<float>(speckle_range / ray_norm(x, y));
        ring.at<uint8_t>(y, x) = 255;
      }
    }
    draw_speckle(depth, speckle, 16.f, 2.0f, 5.f);
    return std::make_pair(depth, ring);
  };
  // The blob's radius is ~16 px: 4 radii reach ~64 px.
  const auto [near_depth, near_ring] = ring_at(30, 40);
  const auto [far_depth, far_ring] = ring_at(80, 90);
  int far_taken_without = -1;
  for (const double factor : {0.0, 4.0}) {
    PipelineParameters params;
    params.reprojection.halo_radius_factor = factor;
    Pipeline near_pipeline(params), far_pipeline(params);
    const PipelineResult& near = near_pipeline.process(frame_of(near_depth, 0), sonar_at(2.0, 0));
    ASSERT_EQ(near.detections.size(), 1u) << factor;
    const int near_taken = cv::countNonZero(near.mask & near_ring);
    const PipelineResult& far = far_pipeline.process(frame_of(far_depth, 0), sonar_at(2.0, 0));
    ASSERT_EQ(far.detections.size(), 1u) << factor;
    const int far_taken = cv::countNonZero(far.mask & far_ring);
    // The sparse rule alone takes only the streaks' edges (their 5x5 fill is under half).
    EXPECT_LE(far_taken, cv::countNonZero(far_ring) / 5) << factor << ": a solid ring 5 radii out is a surface";
    if (factor > 0) {
      EXPECT_EQ(near_taken, cv::countNonZero(near_ring)) << "the solid halo next to the speckle is glass";
      EXPECT_EQ(far_taken, far_taken_without) << "beyond the halo's disc the factor changes nothing";
    } else {
      EXPECT_LE(near_taken, cv::countNonZero(near_ring) / 5) << "the sparse rule alone leaves most of a solid ring";
      far_taken_without = far_taken;
    }
  }
}

TEST(Pipeline, SixteenBitInputGivesSixteenBitOutputInMillimetres) {
  cv::Mat depth = framed_pane(kPane, 1.5f);
  draw_speckle(depth, {320.f, 240.f}, 16.f, 1.5f, 5.f);
  const cv::Mat mm = to_millimetres(depth);
  Pipeline pipeline;
  pipeline.process(frame_of(mm, 0), sonar_at(1.5, 0));
  const auto& r = pipeline.process(frame_of(mm, kFramePeriodNs), sonar_at(1.5, kFramePeriodNs));
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_EQ(r.fused.type(), CV_16UC1);
  EXPECT_NEAR(r.fused.at<uint16_t>(240, 200), 1500, 5);  // head-on pane: ~1.5 m everywhere
  EXPECT_EQ(r.fused.at<uint16_t>(5, 5), 1500);
}

TEST(Pipeline, WritesIntoTheCallersBuffersWhenTheyFitAndUsesItsOwnWhenNot) {
  cv::Mat depth = framed_pane(kPane, 1.5f);
  draw_speckle(depth, {320.f, 240.f}, 16.f, 1.5f, 5.f);
  const cv::Mat mm = to_millimetres(depth);
  Pipeline own, given;
  std::vector<uint8_t> fused_bytes(640 * 480 * 2, 0xAB), mask_bytes(640 * 480, 0xCD);  // stale bytes
  for (int i = 0; i < 2; ++i) {
    const int64_t stamp = i * kFramePeriodNs;
    const PipelineResult& expected = own.process(frame_of(mm, stamp), sonar_at(1.5, stamp));
    given.set_output(cv::Mat(480, 640, CV_16UC1, fused_bytes.data()), cv::Mat(480, 640, CV_8UC1, mask_bytes.data()));
    const PipelineResult& r = given.process(frame_of(mm, stamp), sonar_at(1.5, stamp));
    EXPECT_EQ(r.fused.data, fused_bytes.data());
    EXPECT_EQ(r.mask.data, mask_bytes.data());
    EXPECT_EQ(cv::norm(r.fused, expected.fused, cv::NORM_INF), 0.0) << "frame " << i;
    EXPECT_EQ(cv::norm(r.mask, expected.mask, cv::NORM_INF), 0.0) << "frame " << i;
    EXPECT_EQ(r.detections.size(), expected.detections.size());
  }
  ASSERT_EQ(given.last_result().detections.size(), 1u);
  EXPECT_GT(cv::countNonZero(given.last_result().mask), 100000);
  // Buffers of another size or type are not written: the pipeline takes its own.
  std::vector<uint8_t> small(320 * 240 * 2, 0xAB);
  given.set_output(cv::Mat(240, 320, CV_16UC1, small.data()), cv::Mat(480, 640, CV_32FC1));
  const PipelineResult& r = given.process(frame_of(mm, 2 * kFramePeriodNs), sonar_at(1.5, 2 * kFramePeriodNs));
  EXPECT_NE(r.fused.data, small.data());
  EXPECT_EQ(r.fused.size(), mm.size());
  EXPECT_EQ(r.mask.type(), CV_8UC1);
  EXPECT_EQ(std::count(small.begin(), small.end(), uint8_t{0xAB}), static_cast<long>(small.size()));
}

TEST(Pipeline, SpeckleOnClutterIsRejectedByEmptySpaceUnlessSonarRemovesTheClutter) {
  cv::Mat depth = framed_pane(kPane, 2.0f);
  // Shelves 1.5 m behind the pane: bars 6 px wide every 12 px, half the view through the pane.
  for (int x = 200; x < 460; x += 12) depth(cv::Rect(x, 120, 6, 240)).setTo(3.5f);
  draw_speckle(depth, {330.f, 240.f}, 16.f, 2.0f, 5.f);
  int behind = 0;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) behind += depth.at<float>(y, x) > 2.1f;
  PipelineParameters no_sonar = make_preset("preset3");
  no_sonar.sonar.enabled = false;
  Pipeline blind(no_sonar);
  blind.process(frame_of(depth, 0), std::nullopt);
  const auto& without = blind.process(frame_of(depth, kFramePeriodNs), std::nullopt);
  EXPECT_TRUE(without.detections.empty());
  for (const auto& c : without.candidates) {
    if (cv::norm(c.pixel - cv::Point2f(330.f, 240.f)) < 5.f) {
      EXPECT_EQ(c.outcome, CandidateOutcome::kNotEmpty);
    }
  }

  Pipeline with_sonar;  // preset 3
  with_sonar.process(frame_of(depth, 0), sonar_at(2.0, 0));
  const auto& with = with_sonar.process(frame_of(depth, kFramePeriodNs), sonar_at(2.0, kFramePeriodNs));
  EXPECT_EQ(with.sonar, SonarStatus::kUsed);
  EXPECT_EQ(with.filtered_pixels, behind);
  ASSERT_EQ(with.detections.size(), 1u);
  EXPECT_GT(iou(with.mask, kPane), 0.999);
}

TEST(Pipeline, NoGlassNoDetection) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.5f));
  depth(cv::Rect(200, 100, 100, 300)).setTo(1.2f);  // a box in a room
  Pipeline pipeline;
  for (int i = 0; i < 5; ++i) {
    const auto& r = pipeline.process(frame_of(depth, i * kFramePeriodNs), sonar_at(1.2, i * kFramePeriodNs));
    EXPECT_TRUE(r.detections.empty());
    EXPECT_EQ(cv::countNonZero(r.mask), 0);
  }
}

TEST(Pipeline, RejectsUnreadableFramesWithTypedErrors) {
  Pipeline pipeline;
  auto code_of = [&](const DepthFrameView& frame) {
    try {
      pipeline.process(frame, std::nullopt);
    } catch (const InputError& e) {
      return std::optional<InputErrorCode>(e.code());
    }
    return std::optional<InputErrorCode>();
  };
  EXPECT_EQ(code_of(frame_of(cv::Mat(), 0)), InputErrorCode::kEmptyImage);
  EXPECT_EQ(code_of(frame_of(cv::Mat(480, 640, CV_8UC1, cv::Scalar(1)), 0)), InputErrorCode::kUnsupportedEncoding);
  auto bad = frame_of(cv::Mat(480, 640, CV_32FC1, cv::Scalar(1.f)), 0);
  bad.intrinsics.fx = 0;
  EXPECT_EQ(code_of(bad), InputErrorCode::kBadIntrinsics);
  bad.intrinsics = vga_intrinsics();
  bad.intrinsics.cy = std::nan("");
  EXPECT_EQ(code_of(bad), InputErrorCode::kBadIntrinsics);
}

TEST(Pipeline, NaNInfAndNegativeDepthMeanNoReturn) {
  cv::Mat depth = framed_pane(kPane, 2.0f);
  draw_speckle(depth, {330.f, 230.f}, 16.f, 2.0f, 5.f);
  // Poison the empty pane with values that mean "no return".
  for (int x = 110; x < 530; x += 3) {
    depth.at<float>(70, x) = std::nanf("");
    depth.at<float>(400, x) = -1.f;
    depth.at<float>(410, x) = -std::numeric_limits<float>::infinity();
    depth.at<float>(80, x) = std::numeric_limits<float>::infinity();
  }
  Pipeline pipeline;
  pipeline.process(frame_of(depth, 0), sonar_at(2.0, 0));
  const auto& r = pipeline.process(frame_of(depth, kFramePeriodNs), sonar_at(2.0, kFramePeriodNs));
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_GT(iou(r.mask, kPane), 0.999);
  EXPECT_TRUE(std::isfinite(r.fused.at<float>(70, 110)));  // filled with the pane
}

TEST(Pipeline, AllInvalidFrameIsProcessedAsEmpty) {
  Pipeline pipeline;
  const auto& r = pipeline.process(frame_of(cv::Mat(480, 640, CV_32FC1, cv::Scalar(std::nanf(""))), 0), std::nullopt);
  EXPECT_FALSE(r.valid_pixels);
  EXPECT_TRUE(r.detections.empty());
  EXPECT_EQ(cv::countNonZero(r.mask), 0);
  EXPECT_EQ(r.sonar, SonarStatus::kMissing);
}

TEST(Pipeline, StaleAndInvalidSonarSkipTheFilterAndSaySo) {
  cv::Mat depth = framed_pane(kPane, 2.0f);
  Pipeline pipeline;
  const int64_t t = 5'000'000'000;
  EXPECT_EQ(pipeline.process(frame_of(depth, t), sonar_at(2.0, t - 900'000'000)).sonar, SonarStatus::kStale);
  EXPECT_EQ(pipeline.process(frame_of(depth, t + 1), sonar_at(std::nan(""), t)).filtered_pixels, 0);
  EXPECT_EQ(pipeline.process(frame_of(depth, t + 2), sonar_at(std::nan(""), t)).sonar, SonarStatus::kInvalid);
  EXPECT_EQ(pipeline.process(frame_of(depth, t + 3), sonar_at(1.0, t)).sonar, SonarStatus::kUsed);
}

TEST(Pipeline, SonarAgreementConfirmsTheSpeckleOnTheFirstFrame) {
  cv::Mat depth = framed_pane(kPane, 2.0f);
  draw_speckle(depth, {330.f, 230.f}, 16.f, 2.0f, 5.f);
  Pipeline agreeing;  // the default: tracker.sonar_agreement_m 0.1
  const auto& first = agreeing.process(frame_of(depth, 0), sonar_at(2.05, 0));
  ASSERT_EQ(first.detections.size(), 1u);
  EXPECT_EQ(first.detections.front().hits, 1u);
  EXPECT_GT(iou(first.mask, kPane), 0.999);
  // An echo 0.3 m farther than the speckle (the filter still keeps the pane) does not agree.
  Pipeline disagreeing;
  EXPECT_TRUE(disagreeing.process(frame_of(depth, 0), sonar_at(2.3, 0)).detections.empty());
  EXPECT_EQ(disagreeing.process(frame_of(depth, kFramePeriodNs), sonar_at(2.3, kFramePeriodNs)).detections.size(), 1u);
}

TEST(Pipeline, StampGoingBackwardsResetsTheTracks) {
  cv::Mat depth = framed_pane(kPane, 2.0f);
  draw_speckle(depth, {330.f, 230.f}, 16.f, 2.0f, 5.f);
  Pipeline pipeline(temporal_check_only());
  pipeline.process(frame_of(depth, 10 * kFramePeriodNs), sonar_at(2.0, 10 * kFramePeriodNs));
  const auto& r = pipeline.process(frame_of(depth, 3 * kFramePeriodNs), sonar_at(2.0, 3 * kFramePeriodNs));
  EXPECT_TRUE(r.tracker_reset);
  EXPECT_TRUE(r.detections.empty()) << "the earlier hit no longer counts";
  const auto& next = pipeline.process(frame_of(depth, 4 * kFramePeriodNs), sonar_at(2.0, 4 * kFramePeriodNs));
  EXPECT_FALSE(next.tracker_reset);
  EXPECT_EQ(next.detections.size(), 1u);
}

}  // namespace
}  // namespace glassfuse::test
