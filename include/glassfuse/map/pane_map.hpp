#pragma once
// The pane map: glass panes remembered in the world frame. Each confirmed speckle detection with a
// pose is an observation (a plane and the filled region's outline on it); observations of one pane
// merge with weights; a pane is tentative until map.confirm_count observations; frames whose depth
// contradicts a pane (returns well in front of it across much of its view) count against it, and
// map.drop_count of them in a row drop it. No DDS, no I/O: the node and the offline tools share it.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "glassfuse/map/map_parameters.hpp"

namespace glassfuse {

struct MapPane {
  uint32_t id = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // world, unit
  double offset = 0;                                  // normal . X = offset on the pane, m
  // In-plane frame of the polygon: X = origin + a * axis_u + b * axis_v.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), axis_u = Eigen::Vector3d::UnitX(), axis_v = Eigen::Vector3d::UnitY();
  std::vector<Eigen::Vector2d> polygon;  // convex outline (a, b), m, counter-clockwise
  double weight = 0;                     // merged observation weight (capped at map.max_weight)
  uint32_t observations = 0;
  uint32_t frames_seen = 0;              // the frames (stamps) those observations came in
  int64_t first_seen_ns = 0, last_seen_ns = 0;
  int contradictions = 0;                // consecutive contradicting frames
  bool confirmed = false;
  bool prior = false;                    // loaded from a map of an earlier flight (load_prior)
  // The parallax test (MapParams::parallax_min_deg): one speckle's viewpoint, spot and normal.
  struct Sighting {
    Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero(), spot = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();
    int64_t stamp_ns = 0;
  };
  // The first speckle's (the reference), and the later speckles' votes.
  bool has_reference = false;
  Sighting reference;
  // The last few sightings from distinct frames: a pair with a short baseline votes where the
  // reference's baseline is too long (the drift allowance grows with it) or subtends too little.
  static constexpr int kRecentSightings = 4;
  std::array<Sighting, kRecentSightings> recent{};
  int recent_count = 0;                  // sightings stored so far (the ring holds the last kRecentSightings)
  int specular_votes = 0, diffuse_votes = 0;
  double baseline_m = 0;                 // the last sighting's viewpoint from the reference's, m
  double subtended_rad = 0;              // ...and the angle the two subtend at the reference spot
  bool refuted = false;                  // a diffuse thing: never confirmed or drawn again
  // The test's word so far: a diffuse thing (refuted, or more diffuse votes than specular ones).
  bool looks_diffuse() const { return refuted || diffuse_votes > specular_votes; }

  Eigen::Vector3d vertex(size_t i) const { return origin + polygon[i].x() * axis_u + polygon[i].y() * axis_v; }
  std::vector<Eigen::Vector3d> outline_world() const;
  double area_m2() const;
  // 1 for a pane nothing speaks against, falling to 0 as contradicting frames reach map.drop_count.
  double confidence(const MapParams& params) const;
};

// One speckle detection placed in the world: its pane's plane and the filled region's outline
// (points on that plane, world frame).
struct PaneObservation {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  std::vector<Eigen::Vector3d> outline;
  int64_t stamp_ns = 0;
  // false: an opening in a known pane's wall (wall_openings.hpp), not a speckle. It counts towards
  // map.confirm_count like a speckle but does not clear what the depth and sonar said against a pane.
  bool speckle = true;
  // The camera's position (world) when a speckle was seen; NaN: unknown (no parallax test). The
  // spot, where the camera's ray meets the plane at normal incidence, follows from it.
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool has_viewpoint() const { return speckle && viewpoint.allFinite(); }
  Eigen::Vector3d spot() const { return viewpoint - (normal.dot(viewpoint) - offset) * normal; }
};

// A confirmed pane of an earlier flight's map (map.yaml), as io::read_map_file checked it: unit
// normal, a polygon of >= 3 world points on its plane with an area.
struct PriorPane {
  uint32_t id = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  std::vector<Eigen::Vector3d> outline;
  uint32_t observations = 1;
  int64_t first_seen_ns = 0, last_seen_ns = 0;
};

struct PaneMapCounters {
  uint64_t observations = 0, created = 0, merged = 0, confirmed = 0;
  uint64_t dropped_contradicted = 0, expired_tentative = 0, evicted = 0, refused_observations = 0;
  uint64_t prior_loaded = 0, prior_dropped = 0;  // prior panes loaded, and of them dropped by contradiction
  uint64_t heard_past = 0;                        // frames whose sonar echo came from beyond a pane
  uint64_t opening_observations = 0;              // observations that were openings in a known wall
  uint64_t refuted_parallax = 0;                  // panes the parallax test found diffuse
  uint64_t suspended_parallax = 0;                // confirmed panes un-drawn by a diffuse majority
  uint64_t awaited_parallax = 0;                  // merges that did not confirm a pane: its vote was due
  uint64_t absorbed = 0;                          // speckles at a refuted pane's spot, absorbed by it
};

class PaneMap {
 public:
  explicit PaneMap(const MapParams& params = {});
  void set_parameters(const MapParams& params) { params_ = params; }
  const MapParams& parameters() const { return params_; }

  // Merges into the nearest pane within the gates or starts a tentative one. Returns its id; 0 if
  // the observation is unusable (fewer than 3 outline points, a non-finite plane): counted as refused.
  uint32_t integrate(const PaneObservation& observation);

  // One frame's verdict on a drawn pane: `blocked` of its `drawn` pixels had returns in front;
  // `heard_past`: the sonar's beam lay on the pane and its echo came from beyond it. The depth
  // of frames covering fewer than map.min_view_pixels is not counted; the sonar is.
  void judge(uint32_t id, int drawn, int blocked, bool heard_past = false);
  // Drops contradicted panes and tentative ones not seen for map.tentative_max_age_s.
  void prune(int64_t stamp_ns);
  void clear();
  // Replaces the map with an earlier flight's panes, each confirmed from the start with its saved
  // observation count (weight capped at map.max_weight, so new observations refine it as they
  // would a pane of this flight) and nothing against it. Ids are kept; new panes get higher ones.
  // Returns the panes loaded (an outline whose hull is degenerate is skipped).
  size_t load_prior(const std::vector<PriorPane>& panes);

  const std::vector<MapPane>& panes() const { return panes_; }
  const MapPane* find(uint32_t id) const;
  size_t confirmed_count() const;
  const PaneMapCounters& counters() const { return counters_; }
  // Bumped when a pane is confirmed or dropped or the map is cleared: what "the map changed" means
  // for publishing it. Merges that only refine a pane do not bump it.
  uint64_t revision() const { return revision_; }

 private:
  MapPane* find_mutable(uint32_t id);
  void merge(MapPane& pane, const PaneObservation& observation);
  // The parallax test's vote of one speckle observation on `pane` (MapParams::parallax_min_deg).
  void vote_parallax(MapPane& pane, const PaneObservation& observation);
  // MapParams::parallax_horizon_m: whether the test has spoken for `pane`, or cannot.
  bool parallax_allows_confirmation(const MapPane& pane) const;
  // The refuted pane whose diffuse thing stands within map.distance_gate_m of the observation's spot.
  MapPane* refuted_at(const PaneObservation& observation);
  void make_room();

  MapParams params_;
  std::vector<MapPane> panes_;
  uint32_t next_id_ = 1;
  uint64_t revision_ = 0;
  PaneMapCounters counters_;
};

// The in-plane frame for a normal: axis_u horizontal where possible (world y is down).
void plane_axes(const Eigen::Vector3d& normal, Eigen::Vector3d& axis_u, Eigen::Vector3d& axis_v);

}  // namespace glassfuse
