#include "glassfuse/tracker.hpp"

#include <algorithm>
#include <cmath>

namespace glassfuse {

SpeckleTracker::SpeckleTracker(const TrackerParams& params) { set_params(params); }

void SpeckleTracker::set_params(const TrackerParams& params) {
  params_ = params;
  tracks_.reserve(static_cast<size_t>(params.max_tracks));
  track_taken_.reserve(static_cast<size_t>(params.max_tracks));
}

void SpeckleTracker::reset() {
  tracks_.clear();
  next_id_ = 1;
}

const std::vector<int>& SpeckleTracker::update(const std::vector<TrackObservation>& observations, int64_t stamp_ns) {
  const auto max_age_ns = static_cast<int64_t>(params_.max_age_s * 1e9);
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) { return stamp_ns - t.last_seen_ns > max_age_ns; }),
                tracks_.end());

  assignment_.assign(observations.size(), -1);
  track_taken_.assign(tracks_.size(), 0);
  const double gate2 = params_.gate_px * params_.gate_px;
  // Greedy: repeatedly join the closest free observation-track pair inside the gate.
  for (;;) {
    double best = gate2;
    int best_obs = -1, best_track = -1;
    for (size_t o = 0; o < observations.size(); ++o) {
      if (assignment_[o] >= 0) continue;
      for (size_t t = 0; t < tracks_.size(); ++t) {
        if (track_taken_[t]) continue;
        if (std::abs(observations[o].depth_m - tracks_[t].depth_m) > params_.gate_depth_m) continue;
        const double dx = observations[o].pixel.x - tracks_[t].pixel.x;
        const double dy = observations[o].pixel.y - tracks_[t].pixel.y;
        const double d2 = dx * dx + dy * dy;
        if (d2 <= best) {
          best = d2;
          best_obs = static_cast<int>(o);
          best_track = static_cast<int>(t);
        }
      }
    }
    if (best_obs < 0) break;
    assignment_[static_cast<size_t>(best_obs)] = best_track;
    track_taken_[static_cast<size_t>(best_track)] = 1;
  }

  for (size_t o = 0; o < observations.size(); ++o) {
    int index = assignment_[o];
    if (index < 0) {
      if (static_cast<int>(tracks_.size()) >= params_.max_tracks) continue;  // full: observation unused
      Track track;
      track.id = next_id_++;
      tracks_.push_back(track);
      index = static_cast<int>(tracks_.size()) - 1;
      assignment_[o] = index;
    }
    Track& track = tracks_[static_cast<size_t>(index)];
    track.pixel = observations[o].pixel;
    track.depth_m = observations[o].depth_m;
    track.hits += 1;
    track.last_seen_ns = stamp_ns;
    track.sonar_agreed = track.sonar_agreed || observations[o].sonar_agrees;
    // Recomputed from the counts each time, so a parameter change applies to live tracks too.
    track.confirmed = track.hits > static_cast<uint32_t>(params_.required_count) ||
                      (params_.sonar_agreement_m > 0 && track.sonar_agreed);
  }
  return assignment_;
}

}  // namespace glassfuse
