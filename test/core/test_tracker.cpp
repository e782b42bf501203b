#include <gtest/gtest.h>

#include "glassfuse/tracker.hpp"

namespace glassfuse::test {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(Tracker, ConfirmedOnTheHitThatExceedsRequiredCount) {
  for (int required = 1; required <= 3; ++required) {
    TrackerParams params;
    params.required_count = required;
    SpeckleTracker tracker(params);
    for (int frame = 1; frame <= 5; ++frame) {
      const auto& assignment = tracker.update({{{320.f + frame, 240.f}, 2.0f}}, frame * 100 * kMs);
      ASSERT_EQ(assignment.size(), 1u);
      const Track& track = tracker.tracks()[static_cast<size_t>(assignment[0])];
      EXPECT_EQ(track.id, 1u) << "one track follows the speckle";
      EXPECT_EQ(track.hits, static_cast<uint32_t>(frame));
      EXPECT_EQ(track.confirmed, frame > required) << "required " << required << " frame " << frame;
    }
  }
}

TEST(Tracker, TrackExpiresAfterMaxAge) {
  TrackerParams params;
  params.max_age_s = 0.5;
  SpeckleTracker tracker(params);
  tracker.update({{{320.f, 240.f}, 2.0f}}, 0);
  tracker.update({}, 500 * kMs);  // exactly max_age: still alive
  ASSERT_EQ(tracker.tracks().size(), 1u);
  tracker.update({}, 501 * kMs);
  EXPECT_TRUE(tracker.tracks().empty());
  // A new sighting starts over with a new id and one hit.
  const auto& assignment = tracker.update({{{320.f, 240.f}, 2.0f}}, 600 * kMs);
  EXPECT_EQ(tracker.tracks()[static_cast<size_t>(assignment[0])].id, 2u);
  EXPECT_EQ(tracker.tracks()[static_cast<size_t>(assignment[0])].hits, 1u);
}

TEST(Tracker, GateSeparatesDistantSpecklesAndDepths) {
  TrackerParams params;
  params.gate_px = 20;
  params.gate_depth_m = 0.3;
  SpeckleTracker tracker(params);
  tracker.update({{{100.f, 100.f}, 2.0f}}, 0);
  tracker.update({{{125.f, 100.f}, 2.0f}}, 100 * kMs);  // 25 px away: outside the gate
  EXPECT_EQ(tracker.tracks().size(), 2u);
  tracker.update({{{126.f, 101.f}, 2.5f}}, 200 * kMs);  // near the second, but 0.5 m deeper
  EXPECT_EQ(tracker.tracks().size(), 3u);
  const auto& assignment = tracker.update({{{127.f, 100.f}, 2.45f}, {{101.f, 99.f}, 2.0f}}, 300 * kMs);
  EXPECT_EQ(tracker.tracks()[static_cast<size_t>(assignment[0])].id, 3u);
  EXPECT_EQ(tracker.tracks()[static_cast<size_t>(assignment[1])].id, 1u);
}

}  // namespace
}  // namespace glassfuse::test
