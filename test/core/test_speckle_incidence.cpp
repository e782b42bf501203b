// Stage 4b: the plane of a speckle's returns must face the camera along its ray.
#include <gtest/gtest.h>

#include <random>

#include "glassfuse/circularity.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/speckle_incidence.hpp"
#include "synthetic.hpp"

namespace glassfuse::test {
namespace {

// A round blob of returns on the plane through the point at `depth_m` on `centre`'s ray, its
// normal tilted `tilt_deg` away from that ray (about the image's vertical axis), with Gaussian
// depth noise `sigma_m`.
void draw_tilted_speckle(cv::Mat& depth, cv::Point2f centre, float radius, double depth_m, double tilt_deg,
                         double sigma_m = 0.0, uint64_t seed = 1) {
  const CameraIntrinsics k = vga_intrinsics();
  const cv::Vec3d ray = cv::normalize(cv::Vec3d((centre.x - k.cx) / k.fx, (centre.y - k.cy) / k.fy, 1.0));
  const cv::Vec3d point = depth_m * cv::Vec3d((centre.x - k.cx) / k.fx, (centre.y - k.cy) / k.fy, 1.0);
  const double t = tilt_deg * CV_PI / 180.0;
  // Rotate the ray about the camera's y axis by the tilt.
  const cv::Vec3d normal(std::cos(t) * ray[0] + std::sin(t) * ray[2], ray[1], -std::sin(t) * ray[0] + std::cos(t) * ray[2]);
  const double offset = normal.dot(point);
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const float dx = static_cast<float>(x) - centre.x, dy = static_cast<float>(y) - centre.y;
      if (dx * dx + dy * dy > radius * radius) continue;
      const cv::Vec3d pixel_ray((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
      const double z = offset / normal.dot(pixel_ray);  // depth along the optical axis
      depth.at<float>(y, x) = static_cast<float>(z + (sigma_m > 0 ? noise(random) : 0.0));
    }
  }
}

BlobIncidence incidence_of(const cv::Mat& depth, cv::Point2f centre, IncidenceParams params = {}) {
  CircularityCheck circularity;
  const SpeckleBlob blob = circularity.measure(depth, centre);
  EXPECT_TRUE(blob.found);
  return measure_incidence(depth, blob, CircularityParams{}.depth_band_m, vga_intrinsics(), params);
}

TEST(SpeckleIncidence, ASpotFacingTheCameraOffAxisMeasuresNearZero) {
  // 150 px right of and 80 px below the centre: the spot's ray is ~16 deg off the optical axis, so a
  // constant-depth blob would measure ~16 deg; the pane perpendicular to the ray measures ~0.
  cv::Mat depth = framed_pane(cv::Rect(60, 40, 520, 400));
  draw_tilted_speckle(depth, {470.f, 320.f}, 18.f, 2.0, 0.0, 0.01);
  const BlobIncidence facing = incidence_of(depth, {470.f, 320.f});
  ASSERT_TRUE(facing.measured);
  EXPECT_LT(facing.angle_deg, 4.f);
  EXPECT_GT(facing.returns, 900);
}

TEST(SpeckleIncidence, AnObliquePatchMeasuresItsTiltAndIsRefused) {
  for (const double tilt : {20.0, 45.0, 62.0}) {
    cv::Mat depth = framed_pane(cv::Rect(60, 40, 520, 400));
    draw_tilted_speckle(depth, {320.f, 240.f}, 18.f, 2.5, tilt, 0.005);
    const BlobIncidence oblique = incidence_of(depth, {320.f, 240.f});
    ASSERT_TRUE(oblique.measured) << tilt;
    EXPECT_NEAR(oblique.angle_deg, tilt, 2.0) << tilt;
    EXPECT_EQ(incidence_passes(oblique, {}), tilt <= IncidenceParams{}.max_angle_deg) << tilt;
  }
}

TEST(SpeckleIncidence, NoisyFarSpotIsNotMeasuredRatherThanRefused) {
  // 8 px at 4 m with 5 cm of noise: the noise spreads the depths more than the spot spans sideways,
  // so no plane can be told; the check then lets the blob pass (the paper's checks still apply).
  cv::Mat depth = framed_pane(cv::Rect(60, 40, 520, 400), 4.5f);
  draw_tilted_speckle(depth, {320.f, 240.f}, 8.f, 4.0, 0.0, 0.05);
  const BlobIncidence far = incidence_of(depth, {320.f, 240.f});
  EXPECT_FALSE(far.measured);
  EXPECT_TRUE(incidence_passes(far, {}));
}

TEST(SpeckleIncidence, TooFewReturnsAreNotMeasured) {
  cv::Mat depth = framed_pane(cv::Rect(60, 40, 520, 400));
  draw_tilted_speckle(depth, {320.f, 240.f}, 1.5f, 2.0, 60.0);
  const BlobIncidence tiny = incidence_of(depth, {320.f, 240.f});
  EXPECT_FALSE(tiny.measured);
  EXPECT_LT(tiny.returns, IncidenceParams{}.min_returns);
}

TEST(SpeckleIncidence, PipelineRefusesAnObliqueStickerAndConfirmsItWhenTheCheckIsOff) {
  // A round opaque sticker at 60 deg in the empty pane: round and isolated, but not specular.
  cv::Mat depth = framed_pane(cv::Rect(60, 40, 520, 400), 2.8f);
  draw_tilted_speckle(depth, {320.f, 240.f}, 17.f, 2.2, 60.0);
  const cv::Mat mm = to_millimetres(depth);
  auto run = [&](double max_angle_deg) {
    PipelineParameters params = make_preset("preset3");
    params.sonar.enabled = false;
    params.speckle.scale_mode = ScaleMode::kFixed;
    params.incidence.max_angle_deg = max_angle_deg;
    Pipeline pipeline(params);
    size_t detections = 0, oblique = 0;
    for (int i = 0; i < 3; ++i) {
      const PipelineResult& r = pipeline.process(frame_of(mm, i * kFramePeriodNs), std::nullopt);
      detections = r.detections.size();
      for (const auto& c : r.candidates) oblique += c.outcome == CandidateOutcome::kOblique ? 1 : 0;
    }
    return std::make_pair(detections, oblique);
  };
  const auto [with_check, refused] = run(30.0);
  EXPECT_EQ(with_check, 0u);
  EXPECT_GE(refused, 3u);
  const auto [without_check, none_refused] = run(90.0);
  EXPECT_EQ(without_check, 1u);
  EXPECT_EQ(none_refused, 0u);
}

}  // namespace
}  // namespace glassfuse::test
