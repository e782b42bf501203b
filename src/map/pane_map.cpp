#include "glassfuse/map/pane_map.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace glassfuse {

namespace {

constexpr double kDegrees = M_PI / 180.0;

struct Box2 {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  void add(const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool overlaps(const Box2& o, double margin) const {
    return lo.x() - margin <= o.hi.x() && o.lo.x() <= hi.x() + margin && lo.y() - margin <= o.hi.y() &&
           o.lo.y() <= hi.y() + margin;
  }
};

Eigen::Vector2d in_plane(const MapPane& pane, const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = x - pane.origin;
  return {d.dot(pane.axis_u), d.dot(pane.axis_v)};
}

// Convex hull of points given in the pane's in-plane frame, counter-clockwise.
std::vector<Eigen::Vector2d> hull(const std::vector<Eigen::Vector2d>& points) {
  std::vector<cv::Point2f> in;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  std::vector<cv::Point2f> out;
  if (in.size() >= 3) cv::convexHull(in, out, /*clockwise=*/false);
  std::vector<Eigen::Vector2d> polygon;
  polygon.reserve(out.size());
  for (const auto& p : out) polygon.emplace_back(p.x, p.y);
  return polygon;
}

// Sets the pane's plane frame and polygon from world points lying (nearly) on its plane.
void set_outline(MapPane& pane, const std::vector<Eigen::Vector3d>& points) {
  plane_axes(pane.normal, pane.axis_u, pane.axis_v);
  pane.origin = pane.offset * pane.normal;
  std::vector<Eigen::Vector2d> flat;
  flat.reserve(points.size());
  for (const auto& x : points) flat.push_back(in_plane(pane, x));
  pane.polygon = hull(flat);
}

}  // namespace

void plane_axes(const Eigen::Vector3d& normal, Eigen::Vector3d& axis_u, Eigen::Vector3d& axis_v) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d reference = std::abs(normal.dot(up)) < 0.9 ? up : Eigen::Vector3d::UnitX();
  axis_u = reference.cross(normal).normalized();
  axis_v = normal.cross(axis_u);
}

std::vector<Eigen::Vector3d> MapPane::outline_world() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(polygon.size());
  for (size_t i = 0; i < polygon.size(); ++i) out.push_back(vertex(i));
  return out;
}

double MapPane::area_m2() const {
  double twice = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return std::abs(twice) / 2;
}

double MapPane::confidence(const MapParams& params) const {
  return std::clamp(1.0 - static_cast<double>(contradictions) / std::max(1, params.drop_count), 0.0, 1.0);
}

PaneMap::PaneMap(const MapParams& params) : params_(params) {}

MapPane* PaneMap::find_mutable(uint32_t id) {
  for (auto& p : panes_) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

const MapPane* PaneMap::find(uint32_t id) const {
  for (const auto& p : panes_) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

size_t PaneMap::confirmed_count() const {
  return static_cast<size_t>(std::count_if(panes_.begin(), panes_.end(), [](const MapPane& p) { return p.confirmed; }));
}

uint32_t PaneMap::integrate(const PaneObservation& observation) {
  ++counters_.observations;
  counters_.opening_observations += observation.speckle ? 0 : 1;
  bool finite = observation.normal.allFinite() && std::isfinite(observation.offset) && observation.normal.norm() > 0.5;
  for (const auto& x : observation.outline) finite = finite && x.allFinite();
  if (!finite || observation.outline.size() < 3) {
    ++counters_.refused_observations;
    return 0;
  }
  PaneObservation o = observation;
  const double length = o.normal.norm();
  o.normal /= length;
  o.offset /= length;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& x : o.outline) centre += x;
  centre /= static_cast<double>(o.outline.size());

  // A speckle where a refuted pane's diffuse thing stands is that thing again: it turns with the
  // viewpoint, so the normal gates would soon start a new pane of it.
  if (MapPane* thing = refuted_at(o)) {
    merge(*thing, o);
    ++counters_.absorbed;
    return thing->id;
  }
  // The nearest pane (by plane distance of the observation's centre) within all three gates.
  const double cos_gate = std::cos(params_.angle_gate_deg * kDegrees);
  MapPane* best = nullptr;
  double best_distance = std::numeric_limits<double>::infinity();
  for (MapPane& pane : panes_) {
    if (pane.refuted || std::abs(pane.normal.dot(o.normal)) < cos_gate) continue;
    const double distance = std::abs(pane.normal.dot(centre) - pane.offset);
    if (distance > params_.distance_gate_m || distance >= best_distance) continue;
    Box2 pane_box, observation_box;
    for (const auto& p : pane.polygon) pane_box.add(p);
    for (const auto& x : o.outline) observation_box.add(in_plane(pane, x));
    if (!pane_box.overlaps(observation_box, params_.overlap_margin_m)) continue;
    best = &pane;
    best_distance = distance;
  }
  if (best != nullptr) {
    merge(*best, o);
    return best->id;
  }
  make_room();
  MapPane pane;
  pane.id = next_id_++;
  pane.normal = o.normal;
  pane.offset = o.offset;
  set_outline(pane, o.outline);
  if (pane.polygon.size() < 3) {  // the outline was degenerate (collinear points)
    ++counters_.refused_observations;
    return 0;
  }
  pane.weight = 1;
  pane.observations = 1;
  pane.frames_seen = 1;
  pane.first_seen_ns = pane.last_seen_ns = o.stamp_ns;
  vote_parallax(pane, o);  // the first speckle with a viewpoint is the reference
  pane.confirmed = params_.confirm_count <= 1;
  if (pane.confirmed) {
    ++counters_.confirmed;
    ++revision_;
  }
  ++counters_.created;
  panes_.push_back(pane);
  return pane.id;
}

void PaneMap::merge(MapPane& pane, const PaneObservation& o) {
  // Align the observation with the pane (glass is seen from both sides), then a weighted mean.
  const double sign = pane.normal.dot(o.normal) < 0 ? -1.0 : 1.0;
  const double w = std::min(pane.weight, params_.max_weight);
  const Eigen::Vector3d normal = (w * pane.normal + sign * o.normal).normalized();
  const double offset = (w * pane.offset + sign * o.offset) / (w + 1.0);
  // The outlines unite: the old polygon and the new outline, both laid onto the new plane.
  std::vector<Eigen::Vector3d> points = pane.outline_world();
  points.insert(points.end(), o.outline.begin(), o.outline.end());
  for (auto& x : points) x -= (normal.dot(x) - offset) * normal;
  MapPane updated = pane;
  updated.normal = normal;
  updated.offset = offset;
  set_outline(updated, points);
  if (updated.polygon.size() >= 3) pane = updated;
  pane.weight += 1.0;
  pane.observations += 1;
  if (o.stamp_ns != pane.last_seen_ns) pane.frames_seen += 1;
  pane.last_seen_ns = std::max(pane.last_seen_ns, o.stamp_ns);
  if (o.speckle) pane.contradictions = 0;  // a speckle on it is the strongest evidence there is
  ++counters_.merged;
  vote_parallax(pane, o);
  const bool due = !pane.confirmed && !pane.refuted && static_cast<int>(pane.observations) >= params_.confirm_count;
  if (due && parallax_allows_confirmation(pane)) {
    pane.confirmed = true;
    ++counters_.confirmed;
    ++revision_;
  } else if (due) {
    ++counters_.awaited_parallax;
  }
}

MapPane* PaneMap::refuted_at(const PaneObservation& o) {
  if (!o.has_viewpoint()) return nullptr;
  const Eigen::Vector3d spot = o.spot();
  MapPane* nearest = nullptr;
  double nearest_distance = params_.distance_gate_m;
  for (MapPane& pane : panes_) {
    if (!pane.refuted) continue;
    const double distance = (pane.reference.spot - spot).norm();
    if (distance <= nearest_distance) {
      nearest = &pane;
      nearest_distance = distance;
    }
  }
  return nearest;
}

bool PaneMap::parallax_allows_confirmation(const MapPane& pane) const {
  if (params_.parallax_min_deg <= 0 || params_.parallax_horizon_m <= 0 || !pane.has_reference || pane.prior) return true;
  if (pane.diffuse_votes > pane.specular_votes) return false;
  if (pane.specular_votes > 0) return true;  // it has spoken: specular
  // No vote yet. A camera that has not moved (a hover: the jitter of a few centimetres) gives the
  // test nothing to go on, and one flying along the pane's normal subtends (next to) nothing at
  // the spot: at the rate its flight has subtended so far, would the minimum come within the
  // horizon? Then the vote is coming: wait for it, up to 3 x confirm_count frames (frames, not
  // sightings: several things merged into one pane give it several sightings a frame).
  constexpr double kHoverM = 0.05;
  if (pane.baseline_m < kHoverM || static_cast<int>(pane.frames_seen) >= 3 * params_.confirm_count) return true;
  const double minimum = params_.parallax_min_deg * kDegrees;
  // The rate is read only from a baseline that the poses' noise cannot fake: the noise turns the
  // subtended angle by up to noise / d, which must be at most half the rate the horizon tells apart.
  const double spot_distance = std::max(1e-3, (pane.reference.viewpoint - pane.reference.spot).norm());
  const double least_baseline = 2 * params_.parallax_position_noise_m * params_.parallax_horizon_m / (spot_distance * minimum);
  if (pane.baseline_m < least_baseline) return false;
  const double within_horizon = pane.subtended_rad / pane.baseline_m * params_.parallax_horizon_m;
  return within_horizon < minimum;
}

namespace {
// One pair of sightings of a pane: the angle their viewpoints subtend at the earlier one's spot
// (what a thing standing there turns by), how far the later one's direction turned, and the
// odometry's orientation drift over their baseline (the poses may disagree by that much, which a
// pane's unturned normal then seems to have turned).
struct ParallaxPair {
  double subtended = 0, turned = 0, drift = 0;
  // Past the minimum, and the drift short of half the angle: where it reaches it, a pane's normal
  // may seem turned as far as a thing's would, and the two cannot be told apart.
  bool votes = false;
  double margin() const { return subtended / 2 - drift; }
};

ParallaxPair parallax_pair(const MapPane::Sighting& earlier, const PaneObservation& later, const MapParams& params) {
  ParallaxPair pair;
  const Eigen::Vector3d from_earlier = earlier.viewpoint - earlier.spot, from_later = later.viewpoint - earlier.spot;
  pair.subtended = std::atan2(from_earlier.cross(from_later).norm(), from_earlier.dot(from_later));
  // A specular spot's direction is the pane's normal whatever the viewpoint: it does not turn.
  pair.turned = std::acos(std::clamp(std::abs(later.normal.dot(earlier.normal)), 0.0, 1.0));
  pair.drift = params.parallax_drift_deg_per_m * kDegrees * (later.viewpoint - earlier.viewpoint).norm();
  pair.votes = pair.subtended >= params.parallax_min_deg * kDegrees && pair.drift < pair.subtended / 2;
  return pair;
}
}  // namespace

void PaneMap::vote_parallax(MapPane& pane, const PaneObservation& o) {
  if (params_.parallax_min_deg <= 0 || !o.has_viewpoint()) return;
  const MapPane::Sighting sighting{o.viewpoint, o.spot(), o.normal, o.stamp_ns};
  const auto take_as_reference = [&] {
    pane.has_reference = true;
    pane.reference = sighting;
  };
  // The first sighting of each frame joins the recent ones (several in one frame share a viewpoint).
  const auto remember = [&] {
    const int last = (pane.recent_count + MapPane::kRecentSightings - 1) % MapPane::kRecentSightings;
    if (pane.recent_count > 0 && pane.recent[last].stamp_ns == o.stamp_ns) return;
    pane.recent[pane.recent_count % MapPane::kRecentSightings] = sighting;
    ++pane.recent_count;
  };
  if (!pane.has_reference) {
    take_as_reference();
    remember();
    return;
  }
  const ParallaxPair first = parallax_pair(pane.reference, o, params_);
  pane.baseline_m = (o.viewpoint - pane.reference.viewpoint).norm();
  pane.subtended_rad = first.subtended;
  // Every sighting past the minimum votes against the same reference, so a thing seen for a few
  // frames gets its votes. Where that pair cannot vote (too little angle yet, or a baseline so long
  // that the drift allowance swallows it: an approach along the line of sight, then a turn away
  // from it), the recent sighting whose pair with this one tells the two apart best votes instead.
  ParallaxPair vote = first;
  const int stored = std::min(pane.recent_count, MapPane::kRecentSightings);
  for (int k = 0; !first.votes && k < stored; ++k) {
    const MapPane::Sighting& r = pane.recent[static_cast<size_t>(k)];
    if (r.stamp_ns == o.stamp_ns) continue;
    const ParallaxPair pair = parallax_pair(r, o, params_);
    if (pair.votes && (!vote.votes || pair.margin() > vote.margin())) vote = pair;
  }
  remember();
  if (vote.votes) (vote.turned > vote.subtended / 2 + vote.drift ? pane.diffuse_votes : pane.specular_votes) += 1;
  // Past 4x the minimum this sighting becomes the reference, so a vote's baseline, and the
  // odometry's drift over it, stays short.
  if (first.subtended >= 4 * params_.parallax_min_deg * kDegrees) take_as_reference();
  // More diffuse votes than specular ones: not drawn until a specular vote evens them (merge
  // confirms it again then); two that outnumber them refute it.
  if (pane.confirmed && pane.looks_diffuse()) {
    pane.confirmed = false;
    ++counters_.suspended_parallax;
    ++revision_;
  }
  if (pane.refuted || pane.diffuse_votes < 2 || pane.diffuse_votes <= pane.specular_votes) return;
  pane.refuted = true;
  ++counters_.refuted_parallax;
  if (pane.confirmed) {
    pane.confirmed = false;
    ++revision_;
  }
}

void PaneMap::make_room() {
  if (static_cast<int>(panes_.size()) < params_.max_panes || panes_.empty()) return;
  // The stalest tentative pane, else the stalest of all.
  auto stalest = panes_.end();
  for (auto it = panes_.begin(); it != panes_.end(); ++it) {
    const bool better = stalest == panes_.end() || (!it->confirmed && stalest->confirmed) ||
                        (it->confirmed == stalest->confirmed && it->last_seen_ns < stalest->last_seen_ns);
    if (better) stalest = it;
  }
  if (stalest->confirmed) ++revision_;
  panes_.erase(stalest);
  ++counters_.evicted;
}

void PaneMap::judge(uint32_t id, int drawn, int blocked, bool heard_past) {
  MapPane* pane = find_mutable(id);
  if (pane == nullptr || (drawn < params_.min_view_pixels && !heard_past)) return;
  counters_.heard_past += heard_past ? 1 : 0;
  if (heard_past || static_cast<double>(blocked) >= params_.contradiction_fraction * drawn) {
    ++pane->contradictions;
  } else {
    pane->contradictions = 0;
  }
}

void PaneMap::prune(int64_t stamp_ns) {
  const auto max_age = static_cast<int64_t>(params_.tentative_max_age_s * 1e9);
  const auto end = std::remove_if(panes_.begin(), panes_.end(), [&](const MapPane& p) {
    if (p.contradictions >= params_.drop_count) {
      ++counters_.dropped_contradicted;
      if (p.prior) ++counters_.prior_dropped;
      if (p.confirmed) ++revision_;
      return true;
    }
    if (!p.confirmed && stamp_ns - p.last_seen_ns > max_age) {
      ++counters_.expired_tentative;
      return true;
    }
    return false;
  });
  panes_.erase(end, panes_.end());
}

void PaneMap::clear() {
  panes_.clear();
  ++revision_;
}

size_t PaneMap::load_prior(const std::vector<PriorPane>& prior) {
  panes_.clear();
  ++revision_;
  for (const PriorPane& p : prior) {
    if (static_cast<int>(panes_.size()) >= params_.max_panes) break;
    MapPane pane;
    pane.id = p.id;
    pane.normal = p.normal.normalized();
    pane.offset = p.offset / p.normal.norm();
    set_outline(pane, p.outline);
    if (pane.polygon.size() < 3) continue;
    pane.observations = std::max<uint32_t>(1, p.observations);
    pane.weight = std::min(static_cast<double>(pane.observations), params_.max_weight);
    pane.first_seen_ns = p.first_seen_ns;
    pane.last_seen_ns = p.last_seen_ns;
    pane.confirmed = true;
    pane.prior = true;
    panes_.push_back(pane);
    next_id_ = std::max(next_id_, pane.id + 1);
    ++counters_.prior_loaded;
  }
  return panes_.size();
}

}  // namespace glassfuse
