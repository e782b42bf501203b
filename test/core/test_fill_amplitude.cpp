// The fill's two rules that read the amplitude image (docs/pipeline.md, section 8): the mixed
// pixels at the pane's edge (reprojection.edge_spill_ratio) and stray light inside it
// (reprojection.scatter_amplitude_ratio). A head-on pane 2 m away in a wall at the same depth,
// its speckle with a saturated core; the wall (the pane's frame) returns 20000.
#include <gtest/gtest.h>

#include "glassfuse/pipeline.hpp"
#include "synthetic.hpp"

namespace glassfuse::test {
namespace {

const cv::Rect kFillPane(100, 60, 440, 360);
const cv::Point2f kFillSpeckle(330.f, 230.f);
constexpr uint16_t kFrameAmplitude = 20000;

struct AmplitudeScene {
  cv::Mat depth, amplitude;
};

AmplitudeScene amplitude_scene() {
  AmplitudeScene s;
  s.depth = framed_pane(kFillPane, 2.0f);
  draw_speckle(s.depth, kFillSpeckle, 16.f, 2.0f, 5.f);
  s.amplitude = cv::Mat(s.depth.size(), CV_16UC1, cv::Scalar(0));
  s.amplitude.setTo(kFrameAmplitude, s.depth > 0.f);
  for (int y = 0; y < s.depth.rows; ++y) {
    for (int x = 0; x < s.depth.cols; ++x) {
      if (std::hypot(x - kFillSpeckle.x, y - kFillSpeckle.y) <= 5.0) s.amplitude.at<uint16_t>(y, x) = 65535;
    }
  }
  return s;
}

const PipelineResult& process_with_amplitude(Pipeline& pipeline, const AmplitudeScene& s) {
  DepthFrameView frame = frame_of(s.depth, 0);
  frame.amplitude = s.amplitude;
  return pipeline.process(frame, sonar_at(2.0, 0));
}

// The pane's 2 px rim inside its opening reads the frame's depth with a share of its light (the
// lens's core blur): `outer` for the ring next to the frame, `inner` for the next one.
void add_rim(AmplitudeScene& s, uint16_t outer, uint16_t inner) {
  for (int ring = 0; ring < 2; ++ring) {
    const cv::Rect r(kFillPane.x + ring, kFillPane.y + ring, kFillPane.width - 2 * ring, kFillPane.height - 2 * ring);
    for (int y = r.y; y < r.br().y; ++y) {
      for (int x = r.x; x < r.br().x; ++x) {
        if (y != r.y && y != r.br().y - 1 && x != r.x && x != r.br().x - 1) continue;
        s.depth.at<float>(y, x) = 2.0f;
        s.amplitude.at<uint16_t>(y, x) = ring == 0 ? outer : inner;
      }
    }
  }
}

int rim_in_mask(const cv::Mat& mask) {
  cv::Mat rim = mask(kFillPane).clone();
  rim(cv::Rect(2, 2, kFillPane.width - 4, kFillPane.height - 4)).setTo(0);
  return cv::countNonZero(rim);
}

TEST(FillAmplitude, AMixedRimOfTheFramesLightIsGlassAndABrightOneIsTheFrame) {
  const int rim_pixels = 2 * (kFillPane.width + kFillPane.height) - 4 + 2 * (kFillPane.width + kFillPane.height - 4) - 4;
  for (const double ratio : {0.5, 0.0}) {
    PipelineParameters params;
    params.reprojection.edge_spill_ratio = ratio;
    AmplitudeScene dim = amplitude_scene(), bright = amplitude_scene();
    add_rim(dim, 6000, 600);      // 30 % and 3 % of the frame's light: less than half of each pixel is frame
    add_rim(bright, 14000, 600);  // 70 % next to the frame: that pixel is mostly frame
    Pipeline dim_pipeline(params), bright_pipeline(params);
    const PipelineResult& d = process_with_amplitude(dim_pipeline, dim);
    ASSERT_EQ(d.detections.size(), 1u) << ratio;
    EXPECT_EQ(d.amplitude, AmplitudeStatus::kUsed);
    const PipelineResult& b = process_with_amplitude(bright_pipeline, bright);
    ASSERT_EQ(b.detections.size(), 1u) << ratio;
    cv::Mat outside = d.mask.clone();
    outside(kFillPane).setTo(0);
    EXPECT_EQ(cv::countNonZero(outside), 0) << ratio << ": the frame itself is never glass";
    if (ratio > 0) {
      // Both rings of mixed pixels are glass, but for the outer ring's corners and their neighbours
      // (reached only diagonally, a third step out).
      EXPECT_GE(rim_in_mask(d.mask), rim_pixels - 12) << "both rings of mixed pixels are glass";
      // The inner ring is 3 % of the outer ring's 70 %: glass; the outer ring is frame.
      const int outer_ring = 2 * (kFillPane.width + kFillPane.height) - 4;
      EXPECT_GE(rim_in_mask(b.mask), rim_pixels - outer_ring - 4);
      EXPECT_LE(rim_in_mask(b.mask), rim_pixels - outer_ring);
      EXPECT_NEAR(d.fused.at<float>(kFillPane.y, kFillPane.x + 100), 2.0f, 0.01f) << "the pane's depth";
    } else {
      EXPECT_EQ(rim_in_mask(d.mask), 0) << "off: the rim is a surface at the region's edge";
      EXPECT_EQ(rim_in_mask(b.mask), 0);
    }
  }
}

TEST(FillAmplitude, StrayLightInsideThePaneIsGlassAndKeepsItsNearerDepthASurfaceIsNot) {
  // A solid 30 x 30 patch inside the pane, 0.4 m before it: stray light mixed with nearer glare
  // (4 % of the frame's amplitude), or a surface lit by the illuminator (30 %).
  const cv::Rect patch(150, 100, 30, 30);
  for (const uint16_t patch_amplitude : {uint16_t{800}, uint16_t{6000}}) {
    for (const double ratio : {0.1, 0.0}) {
      AmplitudeScene s = amplitude_scene();
      s.depth(patch).setTo(1.6f);
      s.amplitude(patch).setTo(patch_amplitude);
      PipelineParameters params;
      params.reprojection.scatter_amplitude_ratio = ratio;
      Pipeline pipeline(params);
      const PipelineResult& r = process_with_amplitude(pipeline, s);
      ASSERT_EQ(r.detections.size(), 1u);
      const bool stray = patch_amplitude < 0.1 * kFrameAmplitude && ratio > 0;
      EXPECT_EQ(cv::countNonZero(r.mask(patch)), stray ? patch.area() : 0)
          << patch_amplitude << " " << ratio << ": dense and off the pane's plane, only stray light is taken";
      // Glass or not, the fused depth there is what was measured: never moved away from the camera.
      EXPECT_EQ(cv::countNonZero(r.fused(patch) != 1.6f), 0) << patch_amplitude << " " << ratio;
    }
  }
}

}  // namespace
}  // namespace glassfuse::test
