#pragma once
// Tunables of the pane map (src/map/, docs/map.md). Part of PipelineParameters so one table, one
// YAML layout and one parameter service cover them ("map.*").
#include <string>

namespace glassfuse {

struct MapParams {
  bool enabled = true;             // false: no map update, no map fill, no cost
  int confirm_count = 3;           // observations (frames with a merged speckle detection) before a pane is drawn
  double angle_gate_deg = 10.0;    // an observation merges into a pane whose normal is within this...
  double distance_gate_m = 0.15;   // ...whose plane passes within this of the observation's centre...
  double overlap_margin_m = 0.2;   // ...and whose extent, grown by this, overlaps the observation's
  double max_pose_age_s = 0.1;     // a pose further than this from the frame stamp is not used
  double depth_margin_m = 0.1;     // a return nearer than the pane by more than this blocks the fill
                                   // and speaks against the pane; farther by more: seen through glass
  double contradiction_fraction = 0.5;  // a frame contradicts a pane when this share of its pixels is blocked
  int drop_count = 4;              // consecutive contradicting frames that drop a pane
  int min_view_pixels = 400;       // a pane covering fewer pixels in a frame is not judged by it
  double max_depth_m = 4.0;        // panes are drawn up to this depth (the ToF's range)
  int max_panes = 64;              // panes kept; a new one beyond this evicts the stalest tentative one
  double tentative_max_age_s = 5.0;  // a tentative pane not seen again for this long is forgotten
  double max_weight = 20.0;        // observation weight cap: a pane keeps adapting to slow pose drift
  // The parallax test (docs/map.md, "Specular or diffuse"): a specular spot lies where the camera's
  // ray meets the pane at normal incidence, so from another viewpoint its direction in the world
  // stays the pane's normal; a diffuse thing stays at its place, so its direction turns by the
  // angle the two viewpoints subtend at it. Once the viewpoints of a pane's speckles subtend at
  // least this at its first spot, each later speckle votes: its direction turned by more than half
  // that angle is a diffuse thing's. Two such votes, outnumbering the specular ones, refute the
  // pane: never drawn again, it absorbs the thing's later sightings. 0 = off.
  double parallax_min_deg = 2.0;
  // ...and a diffuse vote needs the direction to have turned by that half plus this per metre
  // between the two viewpoints: the odometry's orientation drift (1 deg/m: a poor visual-inertial
  // odometry; good ones drift a tenth of that).
  double parallax_drift_deg_per_m = 1.0;
  // A pane is confirmed once the test has spoken (specular votes at least the diffuse ones) or
  // cannot speak: the camera hovers (its viewpoints within 5 cm), or flies so nearly along the
  // pane's normal that at the rate its viewpoints have subtended angle at the spot so far the
  // minimum would not come within this much flight, or it was seen in 3 x confirm_count frames.
  // Until then its confirm_count sightings wait: a thing confirmed before its first vote would be
  // drawn in every frame after its last sighting. 0 = confirmed at confirm_count, as without the test.
  double parallax_horizon_m = 1.0;
  // The viewpoints' position noise about the course flown (5 mm: a visual-inertial odometry's
  // frame-to-frame noise, a few mm, plus the airframe's wobble). It moves the angle subtended at a
  // spot d away by up to noise / d, so the rate that the horizon's rule extrapolates is read only
  // from a baseline long enough that this error is at most half the rate the rule tells apart:
  // 2 noise horizon / (d min_deg); until then the pane waits (at 3 m: 10 cm of flight; at 1.5 m: 19 cm).
  double parallax_position_noise_m = 0.005;
  // The sonar's beam half-angle (MB1020: about 10 deg) for the sonar check: a pane that faces the
  // sensor within this angle and fills its whole beam echoes at most at its distance along the
  // axis; a fresh reading (moved to the frame's stamp by the camera's velocity) beyond that by
  // more than depth_margin_m + 5 % means nothing hard stands
  // there (a pane taken out, a window opened): the pane is not drawn in that frame and it counts
  // against the pane like a blocked view; a wall opening holding the whole beam that such an echo
  // passes is not filled (a hole). 0 = off.
  double sonar_half_angle_deg = 10.0;
  // Openings in a confirmed pane's wall (docs/map.md, "Openings in a known wall"): where the ToF
  // sees through the pane's plane and the wall's own returns enclose that, below and above too, it
  // is filled as glass and observed into the map, before any speckle shows on it.
  bool fill_openings = true;
  double opening_rim_fraction = 0.75;     // share of an opening's rim, and of its columns (closed below and above), that is the wall
  double opening_max_incidence_deg = 70;  // the wall is looked at only up to this incidence
  double publish_period_s = 1.0;   // the node publishes the map this often (and on change)
  bool reset = false;              // a trigger: setting it true clears the map (it reads false again)
  // A map saved by an earlier flight (map.yaml, docs/map.md "A prior map"), loaded when the node
  // starts or `process` begins, and again whenever this changes; "" = start from an empty map.
  // Read by the callers (the map library does no I/O).
  std::string prior_file;
};

}  // namespace glassfuse
