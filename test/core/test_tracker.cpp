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

TEST(Tracker, SonarAgreementConfirmsOnTheFirstSighting) {
  TrackerParams params;
  params.required_count = 1;
  params.sonar_agreement_m = 0.1;
  SpeckleTracker tracker(params);
  // Two speckles in one frame: the one the sonar corroborates is confirmed at once, the other waits.
  const auto& first = tracker.update({{{100.f, 100.f}, 2.0f, true}, {{400.f, 300.f}, 1.2f, false}}, 0);
  EXPECT_TRUE(tracker.tracks()[static_cast<size_t>(first[0])].confirmed);
  EXPECT_FALSE(tracker.tracks()[static_cast<size_t>(first[1])].confirmed);
  // Confirmed stays confirmed when later frames' sonar no longer agrees (the pane left its cone).
  const auto& second = tracker.update({{{101.f, 100.f}, 2.0f, false}}, 100 * kMs);
  EXPECT_TRUE(tracker.tracks()[static_cast<size_t>(second[0])].confirmed);
  // Switched off at run time, a live track agreed by the sonar alone goes back to tentative.
  TrackerParams off = params;
  off.sonar_agreement_m = 0;
  tracker.set_params(off);
  const auto& third = tracker.update({{{400.f, 300.f}, 1.2f, false}}, 200 * kMs);  // the other's 2nd hit
  EXPECT_TRUE(tracker.tracks()[static_cast<size_t>(third[0])].confirmed);
  off.required_count = 3;
  tracker.set_params(off);
  const auto& fourth = tracker.update({{{101.f, 100.f}, 2.0f, false}}, 300 * kMs);  // 3 hits, none > 3
  EXPECT_FALSE(tracker.tracks()[static_cast<size_t>(fourth[0])].confirmed);
  // Off (0, the paper): agreement counts for nothing.
  params.sonar_agreement_m = 0;
  SpeckleTracker paper(params);
  const auto& only = paper.update({{{100.f, 100.f}, 2.0f, true}}, 0);
  EXPECT_FALSE(paper.tracks()[static_cast<size_t>(only[0])].confirmed);
}

}  // namespace
}  // namespace glassfuse::test
