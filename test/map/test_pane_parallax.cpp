// The pane map's parallax test (MapParams::parallax_min_deg, docs/map.md "Specular or diffuse"):
// a specular spot's direction in the world is its pane's normal from every viewpoint; a diffuse
// thing's direction turns with the viewpoint. Geometry by hand: world frame, metres.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "glassfuse/map/pane_map.hpp"

namespace glassfuse {
namespace {

constexpr int64_t kParallaxFrameNs = 100'000'000;  // 10 Hz

// A speckle seen from `viewpoint` at world point `spot`: its plane is normal to the ray, as the
// pipeline's pane_from_speckle makes it, with a 20 cm square outline about the spot.
PaneObservation parallax_sighting(const Eigen::Vector3d& viewpoint, const Eigen::Vector3d& spot, int frame) {
  PaneObservation o;
  o.normal = (viewpoint - spot).normalized();
  o.offset = o.normal.dot(spot);
  Eigen::Vector3d u, v;
  plane_axes(o.normal, u, v);
  for (double a : {-0.1, 0.1}) {
    for (double b : {-0.1, 0.1}) o.outline.push_back(spot + a * u + b * v);
  }
  o.stamp_ns = frame * kParallaxFrameNs;
  o.viewpoint = viewpoint;
  return o;
}

// The shelving row's approach: 7 cm a frame along z, 20 frames.
Eigen::Vector3d parallax_approach(int frame) { return {0, 0, 0.07 * frame}; }
// A slide of 3 cm a frame sideways, 3 m before a pane facing -z.
Eigen::Vector3d parallax_slide(int frame) { return {0.03 * frame, 0, 0}; }

TEST(PaneParallax, AThingAtAFixedPlaceIsRefutedAndAbsorbsItsLaterSightings) {
  PaneMap map;
  const Eigen::Vector3d item(0.5, 0, 3);  // an item on a shelf, 0.5 m beside the approach
  uint32_t id = 0;
  int refuted_at = -1;
  for (int frame = 0; frame < 20; ++frame) {
    const uint32_t got = map.integrate(parallax_sighting(parallax_approach(frame), item, frame));
    if (frame == 0) id = got;
    EXPECT_EQ(got, id) << "frame " << frame;  // one pane, then the refuted thing, throughout
    // Its vote is coming (the camera moves across its line of sight): never confirmed before it.
    EXPECT_FALSE(map.find(id)->confirmed) << "frame " << frame;
    if (refuted_at < 0 && map.find(id)->refuted) refuted_at = frame;
  }
  const MapPane& thing = *map.find(id);
  EXPECT_TRUE(thing.refuted);
  EXPECT_FALSE(thing.confirmed);
  // Refuted once two sightings from far enough turned as a thing does (the 2 deg come at frame 8).
  EXPECT_GE(refuted_at, 8);
  EXPECT_LE(refuted_at, 10);
  EXPECT_EQ(thing.specular_votes, 0);
  EXPECT_EQ(map.counters().refuted_parallax, 1u);
  EXPECT_EQ(map.counters().absorbed, static_cast<uint64_t>(19 - refuted_at));
  EXPECT_EQ(map.confirmed_count(), 0u);
}

TEST(PaneParallax, AThingIsConfirmedBeforeItsVoteOnlyWithoutTheWaitAndAHoveredPaneAtOnce) {
  const Eigen::Vector3d item(0.5, 0, 3);
  MapParams no_wait;
  no_wait.parallax_horizon_m = 0;
  PaneMap waiting, not_waiting(no_wait);
  for (int frame = 0; frame < 3; ++frame) {
    waiting.integrate(parallax_sighting(parallax_approach(frame), item, frame));
    not_waiting.integrate(parallax_sighting(parallax_approach(frame), item, frame));
  }
  // 14 cm flown across the line of sight, 0.4 deg subtended: the vote is still to come.
  EXPECT_EQ(waiting.confirmed_count(), 0u);
  EXPECT_EQ(waiting.counters().awaited_parallax, 1u);
  EXPECT_EQ(not_waiting.confirmed_count(), 1u);
  // A hover (1 cm of jitter) gives the test nothing: confirm_count sightings confirm, as before.
  PaneMap hovering;
  for (int frame = 0; frame < 3; ++frame) {
    hovering.integrate(parallax_sighting({0.01 * (frame % 2), 0, 0}, {0, 0, 3}, frame));
  }
  EXPECT_EQ(hovering.confirmed_count(), 1u);
}

TEST(PaneParallax, ARateReadFromABaselineThePosesNoiseCanFakeWaits) {
  // 7 cm flown towards a thing 0.5 m beside the approach, 3 m ahead, with 1.2 cm of sideways jitter
  // that keeps the viewpoints on the thing's line of sight: 0 deg subtended, so the rate says no
  // vote would come. From 7 cm that rate is noise (1 cm of jitter is 0.2 deg at 3 m); it is read
  // from 10 cm on (2 x 5 mm x 1 m / (3 m x 2 deg)).
  const Eigen::Vector3d item(0.5, 0, 3);
  auto on_the_line = [&](double z) { return Eigen::Vector3d(item.x() / item.z() * z, 0, z); };
  MapParams trusting;
  trusting.parallax_position_noise_m = 0;
  PaneMap careful, credulous(trusting);
  for (int frame = 0; frame < 3; ++frame) {
    careful.integrate(parallax_sighting(on_the_line(0.035 * frame), item, frame));
    credulous.integrate(parallax_sighting(on_the_line(0.035 * frame), item, frame));
  }
  EXPECT_EQ(careful.confirmed_count(), 0u);
  EXPECT_EQ(careful.counters().awaited_parallax, 1u);
  EXPECT_EQ(credulous.confirmed_count(), 1u) << "read from any baseline past 5 cm, the jitter's rate confirms it";
}

TEST(PaneParallax, TheWaitIsBoundedInFramesNotInSightings) {
  // Two things merged into one pane give it two sightings a frame. Flying 6 cm a frame towards a
  // thing 0.5 m beside the approach, 2 deg would take 11 frames: the wait ends at 3 x confirm_count
  // = 9 frames (18 sightings), not at 9 sightings (frame 4).
  MapParams params;
  params.parallax_position_noise_m = 0;  // the bound alone
  PaneMap map(params);
  const Eigen::Vector3d item(0.5, 0, 3);
  uint32_t id = 0;
  int confirmed_at = -1;
  for (int frame = 0; frame < 12 && confirmed_at < 0; ++frame) {
    const Eigen::Vector3d c(0, 0, 0.06 * frame);
    for (int twice = 0; twice < 2; ++twice) id = map.integrate(parallax_sighting(c, item, frame));
    if (map.find(id)->confirmed) confirmed_at = frame;
  }
  EXPECT_EQ(map.find(id)->frames_seen, 9u);
  EXPECT_EQ(map.find(id)->observations, 18u);
  EXPECT_EQ(confirmed_at, 8);
  EXPECT_EQ(map.find(id)->specular_votes + map.find(id)->diffuse_votes, 0);
}

// The shelving row's flight by hand: 1.4 m along z towards a thing 3 deg off the line, then a
// 3 cm-a-frame slide sideways at 1.8 m from it.
Eigen::Vector3d parallax_approach_then_slide(int frame) {
  return frame <= 14 ? Eigen::Vector3d(0, 0, 0.1 * frame) : Eigen::Vector3d(0.03 * (frame - 14), 0, 1.4);
}

TEST(PaneParallax, WhereTheReferencesBaselineIsTooLongARecentSightingVotes) {
  // Against the first viewpoint the slide's sightings subtend 2-4 deg, but over ~1.4 m of
  // baseline, whose 1.4 deg of drift allowance reaches half of that: that pair cannot vote. A
  // sighting a few frames back, 9-30 cm away, can (drift 0.1-0.3 deg).
  const Eigen::Vector3d thing(0.16, 0, 3.2);
  PaneMap map;
  uint32_t id = 0;
  int refuted_at = -1;
  for (int frame = 0; frame < 30 && refuted_at < 0; ++frame) {
    id = map.integrate(parallax_sighting(parallax_approach_then_slide(frame), thing, frame));
    if (map.find(id)->refuted) refuted_at = frame;
  }
  EXPECT_GE(refuted_at, 15) << "not during the approach: it stands 3 deg off the line of flight";
  EXPECT_LE(refuted_at, 19) << "within 15 cm of the slide";
  // The same slide seen by a pane (its spot the foot of the perpendicular) votes specular.
  PaneMap pane_map;
  for (int frame = 0; frame < 25; ++frame) {
    const Eigen::Vector3d c = parallax_approach_then_slide(frame);
    id = pane_map.integrate(parallax_sighting(c, {c.x(), c.y(), 3.2}, frame));
  }
  EXPECT_FALSE(pane_map.find(id)->refuted);
  EXPECT_TRUE(pane_map.find(id)->confirmed);
  EXPECT_EQ(pane_map.find(id)->diffuse_votes, 0);
  EXPECT_GE(pane_map.find(id)->specular_votes, 5);
}

TEST(PaneParallax, APaneSeenFromASlideKeepsItsNormalAndStaysConfirmed) {
  PaneMap map;
  // The spot is the foot of the perpendicular from each viewpoint: it slides with the camera. The
  // normal wobbles by 0.3 deg (odometry, the spot's centroid).
  uint32_t id = 0;
  for (int frame = 0; frame < 20; ++frame) {
    const Eigen::Vector3d c = parallax_slide(frame);
    PaneObservation o = parallax_sighting(c, {c.x(), c.y(), 3}, frame);
    o.normal = Eigen::AngleAxisd((frame % 2 ? 0.3 : -0.3) * M_PI / 180, Eigen::Vector3d::UnitY()) * o.normal;
    o.offset = o.normal.dot(Eigen::Vector3d(c.x(), c.y(), 3));
    const uint32_t got = map.integrate(o);
    if (frame == 0) id = got;
    EXPECT_EQ(got, id) << "frame " << frame;
  }
  const MapPane& pane = *map.find(id);
  EXPECT_TRUE(pane.confirmed);
  EXPECT_FALSE(pane.refuted);
  // 0.6 m at 3 m subtends 11 deg: every sighting past ~0.1 m of slide voted (the reference moving
  // on once 8 deg away), all specular.
  EXPECT_GE(pane.specular_votes, 12);
  EXPECT_EQ(pane.diffuse_votes, 0);
}

TEST(PaneParallax, AnApproachAlongThePanesNormalDecidesNothing) {
  // Head-on, the foot of the perpendicular does not move: a pane and a thing at the foot look
  // alike, and the test keeps out of it.
  PaneMap map;
  uint32_t id = 0;
  for (int frame = 0; frame < 20; ++frame) {
    id = map.integrate(parallax_sighting(parallax_approach(frame), {0, 0, 3}, frame));
  }
  EXPECT_TRUE(map.find(id)->confirmed);
  EXPECT_EQ(map.find(id)->specular_votes + map.find(id)->diffuse_votes, 0);
}

TEST(PaneParallax, OdometrysDriftOnAMostlyHeadOnPathDoesNotRefuteAPane) {
  // 10 cm a frame towards a pane 3 m ahead, 5 mm a frame sideways; the odometry's yaw drifts 1 deg
  // per metre flown, so the pane's normal, seen through the poses, turns with the distance: at
  // 1.5 m flown the viewpoints subtend ~2.9 deg at the first spot and the normal seems turned by
  // 1.5 deg, more than half of that.
  auto fly = [](const MapParams& params) {
    PaneMap map(params);
    uint32_t id = 0;
    for (int frame = 0; frame < 25; ++frame) {
      const Eigen::Vector3d c(0.005 * frame, 0, 0.1 * frame);
      const Eigen::Vector3d foot(c.x(), c.y(), 3);
      PaneObservation o = parallax_sighting(c, foot, frame);
      const double yaw_error = 1.0 * M_PI / 180 * c.norm();
      o.normal = Eigen::AngleAxisd(yaw_error, Eigen::Vector3d::UnitY()) * o.normal;
      o.offset = o.normal.dot(foot);
      id = map.integrate(o);
    }
    return map.find(id) != nullptr && !map.find(id)->refuted && map.find(id)->confirmed;
  };
  EXPECT_TRUE(fly(MapParams{})) << "1 deg/m allowed for (the default)";
  MapParams no_allowance;
  no_allowance.parallax_drift_deg_per_m = 0;
  EXPECT_FALSE(fly(no_allowance)) << "without the allowance the drift reads as parallax";
}

TEST(PaneParallax, OffOrWithoutViewpointsTheThingIsAPaneAsBefore) {
  MapParams off;
  off.parallax_min_deg = 0;
  PaneMap without_test(off), without_viewpoints;
  const Eigen::Vector3d item(0.5, 0, 3);
  for (int frame = 0; frame < 20; ++frame) {
    PaneObservation o = parallax_sighting(parallax_approach(frame), item, frame);
    without_test.integrate(o);
    o.viewpoint = Eigen::Vector3d::Constant(std::nan(""));
    without_viewpoints.integrate(o);
  }
  for (const PaneMap* map : {&without_test, &without_viewpoints}) {
    EXPECT_EQ(map->counters().refuted_parallax, 0u);
    EXPECT_GE(map->confirmed_count(), 1u);
  }
}

}  // namespace
}  // namespace glassfuse
