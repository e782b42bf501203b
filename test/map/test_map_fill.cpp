// The map stage's fill, pixel by pixel, against a straightforward reference: each pixel's ray cast
// into every confirmed pane's plane (in the world), the hit kept when it lies inside the pane's
// polygon, in front of the camera and within map.max_depth_m, then the fill rules of docs/map.md.
// Three oblique, overlapping panes (one reaching past 4 m), seen from a rolled and yawed pose, over
// returns behind, at and before the panes and a speckle fill already in the mask: so the stage's
// row loop (depth along a row, span clipping, thresholds) is checked at every pixel, in both depth
// encodings and on both of the stage's paths (copy and in place); and the in-place path's contract
// with the pipeline.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/synthetic.hpp"
#include "glassfuse/errors.hpp"
#include "glassfuse/map/map_stage.hpp"
#include "glassfuse/pipeline.hpp"

namespace glassfuse {
namespace {

constexpr int kWidth = 640, kHeight = 480;

Eigen::Vector3d camera_facing_normal(double yaw_deg, double pitch_deg) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(pitch_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return r * -Eigen::Vector3d::UnitZ();
}

// A pane observed three times (map.confirm_count) by a camera at the world origin: the plane through
// `point` with `normal`, its outline the filled box `box`.
void observe_pane(MapStage& stage, const Eigen::Vector3d& point, const Eigen::Vector3d& normal, cv::Rect box,
                  int64_t& stamp_ns) {
  PipelineResult seen;
  seen.fused = cv::Mat::zeros(kHeight, kWidth, CV_16UC1);
  seen.mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  seen.mask(box).setTo(255);
  GlassDetection d;
  d.plane.normal = normal;
  d.plane.offset = normal.dot(point);
  d.region = box;
  d.filled_pixels = static_cast<uint32_t>(box.area());
  seen.detections.push_back(d);
  const cv::Mat no_returns = cv::Mat::zeros(kHeight, kWidth, CV_32FC1);
  for (int n = 0; n < 3; ++n) {
    CameraPose origin;
    origin.stamp_ns = stamp_ns += 100'000'000;
    stage.apply(seen, no_returns, test::vga_intrinsics(), origin.stamp_ns, origin);
  }
}

// What the reference says about one pixel and one pane.
struct Hit {
  bool inside = false;     // the ray meets the pane inside its polygon, 5 cm or more before the camera
  bool drawn = false;      // and no farther than map.max_depth_m
  double z = 0;            // depth along the optical axis
  bool ambiguous = false;  // so close to an edge or a threshold that rounding may decide it
};

Hit cast(const MapPane& pane, const CameraPose& pose, const CameraIntrinsics& k, const MapParams& params, int x,
         int y, float metric) {
  Hit hit;
  const Eigen::Vector3d ray((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);  // camera frame, z = 1
  const Eigen::Vector3d direction = pose.orientation.toRotationMatrix() * ray;
  const double denominator = pane.normal.dot(direction);
  if (std::abs(denominator) < 1e-12) return hit;
  const double t = (pane.offset - pane.normal.dot(pose.position)) / denominator;
  if (!(t > 0.05)) return hit;
  const Eigen::Vector3d p = pose.position + t * direction - pane.origin;
  const Eigen::Vector2d q(p.dot(pane.axis_u), p.dot(pane.axis_v));
  // Inside the convex, counter-clockwise polygon; the nearest edge decides what "near" means.
  double nearest_edge_m = 1e30;
  bool inside = true;
  for (size_t i = 0; i < pane.polygon.size(); ++i) {
    const Eigen::Vector2d a = pane.polygon[i], b = pane.polygon[(i + 1) % pane.polygon.size()];
    const Eigen::Vector2d edge = b - a;
    const double signed_distance = (edge.x() * (q.y() - a.y()) - edge.y() * (q.x() - a.x())) / edge.norm();
    inside = inside && signed_distance >= 0;
    nearest_edge_m = std::min(nearest_edge_m, std::abs(signed_distance));
  }
  const double pixel_m = t / k.fx;  // one pixel on the pane, roughly
  const double tolerance = 1e-5 * t;  // float rounding of the depth is ~1e-7 of it
  hit.z = t;
  hit.inside = inside;
  hit.drawn = inside && t <= params.max_depth_m;
  hit.ambiguous = nearest_edge_m < 1e-3 * pixel_m || std::abs(t - params.max_depth_m) < tolerance ||
                  (metric > 0.f && (std::abs(metric - (t - params.depth_margin_m)) < tolerance ||
                                    std::abs(metric - (t + params.depth_margin_m)) < tolerance));
  return hit;
}

struct Expected {
  cv::Mat mask, ambiguous;  // CV_8UC1
  cv::Mat depth;            // CV_64FC1: the fill's depth where the reference fills
  std::vector<uint32_t> pane_ids;
  // Per confirmed pane, in map order.
  std::vector<int> filled, drawn, blocked, left_at_pane, overlapped, beyond_max_depth;
  std::vector<cv::Rect> boxes;  // of the filled pixels
};

// The fill rules of docs/map.md, pixel by pixel, panes in map order.
Expected reference_fill(const PaneMap& map, const CameraPose& pose, const CameraIntrinsics& k, const MapParams& params,
                        const cv::Mat& metric, const cv::Mat& speckle_mask) {
  Expected e;
  e.mask = speckle_mask.clone();
  e.ambiguous = cv::Mat::zeros(speckle_mask.size(), CV_8UC1);
  e.depth = cv::Mat::zeros(speckle_mask.size(), CV_64FC1);
  for (const MapPane& pane : map.panes()) {
    if (!pane.confirmed) continue;
    e.pane_ids.push_back(pane.id);
    int filled = 0, drawn = 0, blocked = 0, at_pane = 0, overlapped = 0, beyond = 0;
    int x0 = kWidth, x1 = -1, y0 = kHeight, y1 = -1;
    for (int y = 0; y < metric.rows; ++y) {
      for (int x = 0; x < metric.cols; ++x) {
        const float r = metric.at<float>(y, x);
        const Hit hit = cast(pane, pose, k, params, x, y, r);
        if (hit.ambiguous) e.ambiguous.at<uint8_t>(y, x) = 1;
        beyond += hit.inside && !hit.drawn ? 1 : 0;
        if (!hit.drawn) continue;
        ++drawn;
        if (r > 0.f && r < hit.z - params.depth_margin_m) {
          ++blocked;
          continue;
        }
        if (r > 0.f && r <= hit.z + params.depth_margin_m) {
          ++at_pane;
          continue;
        }
        if (e.mask.at<uint8_t>(y, x) != 0) {
          ++overlapped;
          continue;
        }
        e.mask.at<uint8_t>(y, x) = 255;
        e.depth.at<double>(y, x) = hit.z;
        ++filled;
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
    e.filled.push_back(filled);
    e.drawn.push_back(drawn);
    e.blocked.push_back(blocked);
    e.left_at_pane.push_back(at_pane);
    e.overlapped.push_back(overlapped);
    e.beyond_max_depth.push_back(beyond);
    e.boxes.emplace_back(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  }
  return e;
}

// Returns chosen from the first pane's depth by a pattern: none, behind the glass, at the pane (its
// frame), before it (blocked) or anywhere; random where no pane lies.
cv::Mat patterned_returns(const PaneMap& map, const CameraPose& pose, const CameraIntrinsics& k,
                          const MapParams& params) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> anywhere(0.2f, 5.0f);
  cv::Mat metric(kHeight, kWidth, CV_32FC1);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      double z = 0;
      for (const MapPane& pane : map.panes()) {
        const Hit hit = cast(pane, pose, k, params, x, y, 0.f);
        if (pane.confirmed && hit.drawn) {
          z = hit.z;
          break;
        }
      }
      const int cell = ((x / 7) + 3 * (y / 5)) % 6;
      float r = anywhere(rng);
      if (z > 0) {
        if (cell == 0 || cell == 1) r = 0.f;
        if (cell == 2) r = static_cast<float>(z + 0.6);
        if (cell == 3) r = static_cast<float>(z + 0.04);
        if (cell == 4) r = static_cast<float>(z - 0.5);
      }
      metric.at<float>(y, x) = r;
    }
  }
  return metric;
}

class MapFill : public ::testing::TestWithParam<int> {};

TEST_P(MapFill, EqualsARayCastPerPixel) {
  const int encoding = GetParam();
  const CameraIntrinsics k = test::vga_intrinsics();
  MapParams params;
  params.drop_count = 1000;  // the frames here judge; keep every pane
  MapStage stage(params);
  int64_t stamp = 0;
  observe_pane(stage, {-0.3, 0.0, 2.0}, camera_facing_normal(40, 10), {100, 80, 230, 220}, stamp);
  observe_pane(stage, {0.6, 0.2, 3.7}, camera_facing_normal(-30, 0), {360, 150, 260, 310}, stamp);
  observe_pane(stage, {-0.2, -0.1, 2.8}, camera_facing_normal(-15, -20), {200, 40, 250, 210}, stamp);
  ASSERT_EQ(stage.map().confirmed_count(), 3u);

  CameraPose pose;
  pose.stamp_ns = stamp += 100'000'000;
  pose.position = {0.15, -0.05, -0.3};
  pose.orientation = Eigen::AngleAxisd(6 * M_PI / 180, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d::UnitZ());
  const cv::Mat metric = patterned_returns(stage.map(), pose, k, params);

  // The pipeline's result: raw depth everywhere, a speckle fill already in the mask.
  PipelineResult speckle;
  speckle.mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  speckle.mask(cv::Rect(150, 120, 120, 90)).setTo(255);
  cv::Mat raw_mm(kHeight, kWidth, CV_16UC1);
  cv::randu(raw_mm, 300, 5000);
  if (encoding == CV_16UC1) speckle.fused = raw_mm;
  else raw_mm.convertTo(speckle.fused, CV_32FC1, 1e-3);

  const Expected e = reference_fill(stage.map(), pose, k, params, metric, speckle.mask);
  // Every rule is exercised on many pixels, on every pane.
  ASSERT_EQ(e.pane_ids.size(), 3u);
  for (size_t p = 0; p < e.pane_ids.size(); ++p) {
    EXPECT_GT(e.filled[p], 4000) << "pane " << p;
    EXPECT_GT(e.blocked[p], 1000) << "pane " << p;
    EXPECT_GT(e.left_at_pane[p], 1000) << "pane " << p;
  }
  EXPECT_GT(e.overlapped[0], 1000);  // the speckle's pixels
  EXPECT_GT(e.overlapped[2], 1000);  // pane 0's fill before pane 2
  EXPECT_GT(e.beyond_max_depth[1], 1000);  // pane 1 reaches past 4 m: cut inside its rows
  const int ambiguous = cv::countNonZero(e.ambiguous);
  EXPECT_LT(ambiguous, 50);

  const cv::Mat speckle_mask = speckle.mask.clone(), speckle_fused = speckle.fused.clone();
  const PipelineResult& out = stage.apply(speckle, metric, k, pose.stamp_ns, pose);
  // The copying path leaves the pipeline's result as it was.
  EXPECT_EQ(cv::norm(speckle.mask, speckle_mask, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(speckle.fused, speckle_fused, cv::NORM_INF), 0.0);

  int mask_differs = 0, depth_differs = 0, raw_changed = 0;
  double worst_relative = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (e.ambiguous.at<uint8_t>(y, x)) continue;
      const uint8_t m = out.mask.at<uint8_t>(y, x);
      if (m != e.mask.at<uint8_t>(y, x)) {
        ++mask_differs;
        continue;
      }
      const bool map_filled = m != 0 && speckle_mask.at<uint8_t>(y, x) == 0;
      if (!map_filled) {
        const bool same = encoding == CV_16UC1 ? out.fused.at<uint16_t>(y, x) == speckle_fused.at<uint16_t>(y, x)
                                               : out.fused.at<float>(y, x) == speckle_fused.at<float>(y, x);
        raw_changed += same ? 0 : 1;
        continue;
      }
      const double z = e.depth.at<double>(y, x);
      if (encoding == CV_16UC1) {
        // Millimetres, rounded: float rounding may move a value at a .5 boundary by one.
        depth_differs += std::abs(out.fused.at<uint16_t>(y, x) - std::lround(z * 1000)) > 1 ? 1 : 0;
      } else {
        const double relative = std::abs(out.fused.at<float>(y, x) - z) / z;
        worst_relative = std::max(worst_relative, relative);
        depth_differs += relative > 1e-5 ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(mask_differs, 0);
  EXPECT_EQ(depth_differs, 0);
  EXPECT_EQ(raw_changed, 0);
  EXPECT_LT(worst_relative, 1e-5);

  // One map detection per pane with its filled pixels (and the stage's counts of them).
  ASSERT_EQ(out.detections.size(), 3u);
  uint32_t filled_total = 0;
  for (size_t p = 0; p < 3; ++p) {
    const GlassDetection& d = out.detections[p];
    EXPECT_EQ(d.source, DetectionSource::kMap);
    EXPECT_EQ(d.track_id, e.pane_ids[p]);
    EXPECT_NEAR(static_cast<double>(d.filled_pixels), e.filled[p], ambiguous) << "pane " << p;
    // Its box: a pixel off at most where rounding decides an edge pixel.
    EXPECT_LE(std::abs(d.region.x - e.boxes[p].x) + std::abs(d.region.y - e.boxes[p].y) +
                  std::abs(d.region.br().x - e.boxes[p].br().x) + std::abs(d.region.br().y - e.boxes[p].br().y),
              1)
        << "pane " << p;
    filled_total += d.filled_pixels;
  }
  EXPECT_EQ(stage.last_frame().filled_pixels, filled_total);
  EXPECT_EQ(stage.last_frame().panes_drawn, 3);

  // In place (the node's path): the same pixels and detections, written into the result itself.
  PipelineResult in_place;
  in_place.mask = speckle_mask.clone();
  in_place.fused = speckle_fused.clone();
  stage.apply_in_place(in_place, metric, k, pose.stamp_ns, pose);
  EXPECT_EQ(cv::norm(in_place.mask, out.mask, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(in_place.fused, out.fused, cv::NORM_INF), 0.0);
  ASSERT_EQ(in_place.detections.size(), out.detections.size());
  for (size_t p = 0; p < out.detections.size(); ++p) {
    EXPECT_EQ(in_place.detections[p].filled_pixels, out.detections[p].filled_pixels);
    EXPECT_EQ(in_place.detections[p].region, out.detections[p].region);
  }
  // Refused input leaves the result as it was.
  const cv::Mat before = in_place.mask.clone();
  EXPECT_THROW(stage.apply_in_place(in_place, cv::Mat(10, 10, CV_32FC1), k, pose.stamp_ns, pose), InputError);
  EXPECT_EQ(cv::norm(in_place.mask, before, cv::NORM_INF), 0.0);
  EXPECT_EQ(in_place.detections.size(), out.detections.size());
}

// The in-place path relies on the pipeline rewriting its whole result every frame: a map fill drawn
// into Pipeline::last_result() must leave no trace in the next frame's result.
TEST(MapFillInPlace, LeavesNoTraceInThePipelinesNextFrame) {
  const CameraIntrinsics k = test::vga_intrinsics();
  MapStage stage;
  int64_t stamp = 0;
  observe_pane(stage, {0.0, 0.0, 2.0}, camera_facing_normal(20, 0), {120, 90, 400, 300}, stamp);
  ASSERT_EQ(stage.map().confirmed_count(), 1u);
  // A wall at 3 m with an empty pane-sized hole: no speckle, so only the map can fill.
  const cv::Mat depth = test::to_millimetres(test::framed_pane({120, 90, 400, 300}, 3.0f));
  Pipeline mapped, plain;
  CameraPose pose;
  pose.stamp_ns = stamp += 100'000'000;
  mapped.process(test::frame_of(depth, pose.stamp_ns), std::nullopt);
  stage.apply_in_place(mapped.last_result(), mapped.filtered_metres(), k, pose.stamp_ns, pose);
  ASSERT_GT(stage.last_frame().filled_pixels, 50000u);
  ASSERT_GT(cv::countNonZero(mapped.last_result().mask), 50000);
  plain.process(test::frame_of(depth, pose.stamp_ns), std::nullopt);

  const PipelineResult& next = mapped.process(test::frame_of(depth, stamp + 100'000'000), std::nullopt);
  const PipelineResult& reference = plain.process(test::frame_of(depth, stamp + 100'000'000), std::nullopt);
  EXPECT_EQ(cv::norm(next.mask, reference.mask, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(next.fused, reference.fused, cv::NORM_INF), 0.0);
  EXPECT_EQ(next.detections.size(), reference.detections.size());
  for (const GlassDetection& d : next.detections) EXPECT_EQ(d.source, DetectionSource::kSpeckle);
}

INSTANTIATE_TEST_SUITE_P(Encodings, MapFill, ::testing::Values(CV_16UC1, CV_32FC1),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == CV_16UC1 ? "Millimetres" : "Metres");
                         });

}  // namespace
}  // namespace glassfuse
