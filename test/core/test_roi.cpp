// Stage 2 (roi.hpp): the speckle ROI, centred, or moved up by the camera's mount pitch to where a
// vertical pane's speckle lies (the pane's normal is horizontal: fy tan(pitch) above the centre).
#include <gtest/gtest.h>

#include <cmath>

#include "core/synthetic.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/roi.hpp"

namespace glassfuse {
namespace {

using namespace glassfuse::test;

TEST(SpeckleRoi, CentredForALevelMountAndMovedUpByThePitch) {
  const cv::Size vga(640, 480);
  RoiParams params;
  EXPECT_EQ(speckle_roi(vga, vga_intrinsics(), params), cv::Rect(120, 90, 400, 300));
  params.mount_pitch_deg = 5;  // fy tan 5 deg = 52 px
  const int shift = static_cast<int>(std::lround(vga_intrinsics().fy * std::tan(5 * M_PI / 180)));
  EXPECT_EQ(speckle_roi(vga, vga_intrinsics(), params), cv::Rect(120, 90 - shift, 400, 300));
  params.mount_pitch_deg = -5;  // mounted nose up: down
  EXPECT_EQ(speckle_roi(vga, vga_intrinsics(), params), cv::Rect(120, 90 + shift, 400, 300));
  params.mount_pitch_deg = 15;  // 159 px: moved, not shrunk, to stay inside the image
  EXPECT_EQ(speckle_roi(vga, vga_intrinsics(), params), cv::Rect(120, 0, 400, 300));
  params.mount_pitch_deg = -40;
  EXPECT_EQ(speckle_roi(vga, vga_intrinsics(), params), cv::Rect(120, 180, 400, 300));
  params.height = 600;  // larger than the image: clipped to it, wherever the pitch points
  EXPECT_EQ(speckle_roi(vga, vga_intrinsics(), params), cv::Rect(120, 0, 400, 480));
}

TEST(SpeckleRoi, CameraMountedPitchedDownFindsAWallsSpeckleOnlyWithItsPitch) {
  // A pane 1.5 m ahead filling the view; the camera is mounted 20 deg down, so the pane's normal
  // (and its speckle) is 216 px above the image centre: the whole spot lies above the centred ROI
  // (rows 90-389; a spot within a radius of its edge can still give a peak inside it).
  const cv::Rect pane(0, 0, 640, 480);
  cv::Mat depth = framed_pane(pane, 1.5f);
  const PipelineParameters level = make_preset("preset3");
  const float radius = static_cast<float>(expected_speckle_radius_px(level.speckle, 1.5));
  const float row = static_cast<float>(vga_intrinsics().cy - vga_intrinsics().fy * std::tan(20 * M_PI / 180));
  ASSERT_LT(row + radius, 90.f);
  draw_speckle(depth, {320.f, row}, radius, 1.5f, 0.4f * radius);
  auto run = [&](const PipelineParameters& params) {
    Pipeline pipeline(params);
    pipeline.process(frame_of(depth, 0), sonar_at(1.5, 0));
    return pipeline.process(frame_of(depth, kFramePeriodNs), sonar_at(1.5, kFramePeriodNs)).detections.size();
  };
  EXPECT_EQ(run(level), 0u);
  PipelineParameters pitched = level;
  pitched.roi.mount_pitch_deg = 20;
  EXPECT_EQ(run(pitched), 1u);
}

}  // namespace
}  // namespace glassfuse
