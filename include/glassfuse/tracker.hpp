#pragma once
// Stage 6: tracking by detection. A speckle is confirmed once its track's hits exceed
// required_count; a track not seen for max_age is dropped (paper, Temporal Consistency). Not in the
// paper: a speckle that the sonar's echo corroborates (the pane at the speckle's distance) is
// confirmed on its first frame, since two independent sensors agree where one frame of one did not.
#include <cstdint>
#include <vector>
#include <opencv2/core.hpp>

namespace glassfuse {

struct TrackerParams {
  int required_count = 1;   // confirmed when hits > required_count (paper: 1-3)
  double max_age_s = 0.5;   // 5 frames at 10 Hz
  double gate_px = 40.0;    // a detection joins a track whose speckle is this close
  double gate_depth_m = 0.3;
  int max_tracks = 32;
  double sonar_agreement_m = 0.1;  // > 0: an observation within this of the sonar range confirms its track
};

struct Track {
  uint32_t id = 0;
  cv::Point2f pixel;
  float depth_m = 0;
  uint32_t hits = 0;
  int64_t last_seen_ns = 0;
  bool confirmed = false;
  bool sonar_agreed = false;  // some sighting had the sonar's agreement
};

struct TrackObservation {
  cv::Point2f pixel;
  float depth_m;
  bool sonar_agrees = false;  // the sonar's range matches the speckle's distance (tracker.sonar_agreement_m)
};

class SpeckleTracker {
 public:
  explicit SpeckleTracker(const TrackerParams& params = {});

  // Ages out stale tracks, then associates each observation (greedy, nearest first) with a track or
  // starts one. Returns, per observation, the index of its track in tracks().
  const std::vector<int>& update(const std::vector<TrackObservation>& observations, int64_t stamp_ns);
  const std::vector<Track>& tracks() const { return tracks_; }
  void reset();
  void set_params(const TrackerParams& params);
  // Room for `count` observations a frame (the pipeline's budget), so update() never allocates.
  void reserve_observations(size_t count) { assignment_.reserve(count); }

 private:
  TrackerParams params_;
  std::vector<Track> tracks_;
  std::vector<int> assignment_;
  std::vector<char> track_taken_;
  uint32_t next_id_ = 1;
};

}  // namespace glassfuse
