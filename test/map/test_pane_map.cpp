// The pane map's pieces on their own: pose matching by stamp, merging gates, confirmation,
// contradiction and the map's bookkeeping.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/map/pane_map.hpp"

namespace glassfuse {
namespace {

constexpr int64_t kMs = 1'000'000;

CameraPose pose_at(int64_t stamp_ns, Eigen::Vector3d position, double yaw_deg = 0) {
  CameraPose p;
  p.stamp_ns = stamp_ns;
  p.position = position;
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  return p;
}

// A pane facing -z at depth z, spanning [x0, x1] x [y0, y1], as an observation would place it.
PaneObservation square(double z, double x0, double x1, double y0, double y1, int64_t stamp_ns = 0,
                       Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ()) {
  PaneObservation o;
  o.normal = normal.normalized();
  for (double x : {x0, x1}) {
    for (double y : {y0, y1}) o.outline.emplace_back(x, y, z);
  }
  o.offset = o.normal.dot(o.outline.front());
  o.stamp_ns = stamp_ns;
  return o;
}

TEST(PoseHistory, InterpolatesBetweenPosesAndHoldsTheNearestWithinTheAge) {
  PoseHistory history;
  history.push(pose_at(200 * kMs, {2, 0, 0}, 90));
  history.push(pose_at(100 * kMs, {1, 0, 0}, 0));  // out of order on purpose
  const auto middle = history.at(150 * kMs, 100 * kMs);
  ASSERT_TRUE(middle);
  EXPECT_NEAR(middle->position.x(), 1.5, 1e-9);
  const double yaw = 2 * std::atan2(middle->orientation.y(), middle->orientation.w()) * 180 / M_PI;
  EXPECT_NEAR(yaw, 45.0, 1e-6);
  // Past the newest: held (no extrapolation) while within the age, refused beyond it.
  const auto held = history.at(250 * kMs, 100 * kMs);
  ASSERT_TRUE(held);
  EXPECT_NEAR(held->position.x(), 2.0, 1e-9);
  EXPECT_FALSE(history.at(301 * kMs, 100 * kMs));
  EXPECT_FALSE(history.at(-1 * kMs, 100 * kMs));
  // A gap wider than twice the age is not bridged.
  EXPECT_FALSE(history.at(150 * kMs, 40 * kMs));
  EXPECT_FALSE(PoseHistory().at(0, 1'000 * kMs));
}

TEST(PoseHistory, RefusesNonFiniteAndNonUnitPoses) {
  CameraPose p = pose_at(0, {0, 0, 0});
  EXPECT_TRUE(valid_pose(p));
  p.position.x() = std::nan("");
  EXPECT_FALSE(valid_pose(p));
  p = pose_at(0, {0, 0, 0});
  p.orientation.coeffs() *= 2.0;
  EXPECT_FALSE(valid_pose(p));
}

TEST(PaneMap, ObservationsOfOnePaneMergeAndConfirmAtTheCount) {
  MapParams params;
  params.confirm_count = 3;
  PaneMap map(params);
  const uint32_t id = map.integrate(square(2.0, -0.5, 0.0, -0.5, 0.5, 0));
  ASSERT_NE(id, 0u);
  EXPECT_FALSE(map.find(id)->confirmed);
  const uint64_t before = map.revision();
  // 3 cm nearer, 3 deg off, shifted sideways but overlapping: the same pane.
  const Eigen::Vector3d tilted = Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d::UnitY()) * -Eigen::Vector3d::UnitZ();
  EXPECT_EQ(map.integrate(square(1.97, -0.2, 0.4, -0.5, 0.5, 1, tilted)), id);
  EXPECT_FALSE(map.find(id)->confirmed);
  EXPECT_EQ(map.integrate(square(2.0, -0.5, 0.4, -0.5, 0.5, 2)), id);
  const MapPane& pane = *map.find(id);
  EXPECT_TRUE(pane.confirmed);
  EXPECT_GT(map.revision(), before);
  EXPECT_EQ(pane.observations, 3u);
  EXPECT_EQ(map.panes().size(), 1u);
  // The outlines unite: 0.9 m x 1.0 m.
  EXPECT_NEAR(pane.area_m2(), 0.9, 0.05);
  EXPECT_NEAR(std::abs(pane.offset), 1.99, 0.02);
}

TEST(PaneMap, GatesKeepDistinctPanesApart) {
  PaneMap map;
  const uint32_t a = map.integrate(square(2.0, -0.5, 0.5, -0.5, 0.5));
  // 40 cm behind: another plane.
  EXPECT_NE(map.integrate(square(2.4, -0.5, 0.5, -0.5, 0.5)), a);
  // Same plane, 2 m to the side: no overlap.
  EXPECT_NE(map.integrate(square(2.0, 2.5, 3.5, -0.5, 0.5)), a);
  // Turned by 30 deg: another pane.
  const Eigen::Vector3d turned = Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitY()) * -Eigen::Vector3d::UnitZ();
  PaneObservation o = square(2.0, -0.5, 0.5, -0.5, 0.5, 0, turned);
  EXPECT_NE(map.integrate(o), a);
  EXPECT_EQ(map.panes().size(), 4u);
  // The same pane seen from behind (normal reversed) still merges.
  EXPECT_EQ(map.integrate(square(2.0, -0.4, 0.4, -0.4, 0.4, 0, Eigen::Vector3d::UnitZ())), a);
}

// Confirmed on its first observation, judged from 100 px of view, dropped after `drop_count`.
MapParams judging_params(int drop_count) {
  MapParams params;
  params.confirm_count = 1;
  params.drop_count = drop_count;
  params.min_view_pixels = 100;
  return params;
}

TEST(PaneMap, ContradictedPaneIsDroppedAfterTheCountAndASpeckleResetsIt) {
  const MapParams params = judging_params(3);
  PaneMap map(params);
  const uint32_t id = map.integrate(square(2.0, -0.5, 0.5, -0.5, 0.5));
  map.judge(id, 1000, 800);
  map.judge(id, 1000, 800);
  map.integrate(square(2.0, -0.5, 0.5, -0.5, 0.5));  // seen again: the count starts over
  map.judge(id, 1000, 800);
  map.judge(id, 1000, 800);
  map.judge(id, 50, 50);    // too small a view to judge by
  map.judge(id, 1000, 300); // partly occluded is not contradicted
  map.judge(id, 1000, 800);
  map.judge(id, 1000, 800);
  map.prune(0);
  ASSERT_NE(map.find(id), nullptr);
  EXPECT_NEAR(map.find(id)->confidence(params), 1.0 / 3.0, 1e-9);
  map.judge(id, 1000, 800);
  map.prune(0);
  EXPECT_EQ(map.find(id), nullptr);
  EXPECT_EQ(map.counters().dropped_contradicted, 1u);
}

TEST(PaneMap, TheSonarHearingPastAPaneCountsAgainstItAtAnyViewSize) {
  PaneMap map(judging_params(2));
  const uint32_t id = map.integrate(square(2.0, -0.5, 0.5, -0.5, 0.5));
  map.judge(id, 50, 0, true);     // a small view, but the echo came from beyond the pane
  map.judge(id, 1000, 0, false);  // a clear view with nothing against it starts the count over
  map.judge(id, 1000, 0, true);
  map.prune(0);
  ASSERT_NE(map.find(id), nullptr);
  map.judge(id, 20, 0, false);  // too small to judge: the count stands
  map.judge(id, 1000, 0, true);
  map.prune(0);
  EXPECT_EQ(map.find(id), nullptr);
  EXPECT_EQ(map.counters().heard_past, 3u);
  EXPECT_EQ(map.counters().prior_dropped, 0u);  // not a prior pane
}

TEST(PaneMap, TentativePanesExpireAndAFullMapEvictsTheStalest) {
  MapParams params;
  params.max_panes = 2;
  params.tentative_max_age_s = 1.0;
  PaneMap map(params);
  const uint32_t a = map.integrate(square(2.0, 0, 1, 0, 1, 0));
  const uint32_t b = map.integrate(square(2.0, 5, 6, 0, 1, 500 * kMs));
  const uint32_t c = map.integrate(square(2.0, 10, 11, 0, 1, 600 * kMs));  // evicts a
  EXPECT_EQ(map.find(a), nullptr);
  EXPECT_NE(map.find(b), nullptr);
  EXPECT_EQ(map.counters().evicted, 1u);
  map.prune(1550 * kMs);  // b last seen 1.05 s ago
  EXPECT_EQ(map.find(b), nullptr);
  EXPECT_NE(map.find(c), nullptr);
}

TEST(PaneMap, RefusesUnusableObservations) {
  PaneMap map;
  PaneObservation o = square(2.0, 0, 1, 0, 1);
  o.outline.resize(2);
  EXPECT_EQ(map.integrate(o), 0u);
  o = square(2.0, 0, 1, 0, 1);
  o.offset = std::nan("");
  EXPECT_EQ(map.integrate(o), 0u);
  o = square(2.0, 0, 0, 0, 0);  // all points the same: no area
  EXPECT_EQ(map.integrate(o), 0u);
  EXPECT_EQ(map.counters().refused_observations, 3u);
  EXPECT_TRUE(map.panes().empty());
}

}  // namespace
}  // namespace glassfuse
