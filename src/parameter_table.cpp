#include "glassfuse/parameter_table.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "glassfuse/errors.hpp"
#include "glassfuse/nearest_name.hpp"

namespace glassfuse {

namespace {

struct Entry {
  ParameterDescriptor descriptor;
  std::function<ParameterValue(const PipelineParameters&)> get;
  std::function<void(PipelineParameters&, const ParameterValue&)> set;  // value already checked
};

template <class Field>
constexpr ParameterType type_of() {
  if constexpr (std::is_same_v<Field, bool>) return ParameterType::kBool;
  else if constexpr (std::is_same_v<Field, int>) return ParameterType::kInteger;
  else return ParameterType::kDouble;
}

template <class Group, class Field>
Entry field(const std::string& name, Group PipelineParameters::*group, Field Group::*member, double min, double max,
            const std::string& description) {
  Entry entry;
  entry.descriptor.name = name;
  entry.descriptor.type = type_of<Field>();
  entry.descriptor.description = description;
  entry.descriptor.has_range = !std::is_same_v<Field, bool>;
  entry.descriptor.min = min;
  entry.descriptor.max = max;
  entry.descriptor.step = std::is_same_v<Field, int> ? 1 : 0;
  entry.get = [group, member](const PipelineParameters& p) -> ParameterValue {
    const Field value = p.*group.*member;
    if constexpr (std::is_same_v<Field, bool>) return value;
    else if constexpr (std::is_same_v<Field, int>) return static_cast<int64_t>(value);
    else return static_cast<double>(value);
  };
  entry.set = [group, member](PipelineParameters& p, const ParameterValue& v) {
    if constexpr (std::is_same_v<Field, bool>) p.*group.*member = std::get<bool>(v);
    else if constexpr (std::is_same_v<Field, int>) p.*group.*member = static_cast<int>(std::get<int64_t>(v));
    else p.*group.*member = std::get<double>(v);
  };
  return entry;
}

// A string parameter with a fixed set of values; `set` receives an already checked choice.
Entry choice(const std::string& name, const std::string& description, std::vector<std::string> choices,
             std::function<std::string(const PipelineParameters&)> get,
             std::function<void(PipelineParameters&, const std::string&)> set) {
  Entry entry;
  entry.descriptor = {name, ParameterType::kString, description, false, false, 0, 0, 0, std::move(choices)};
  entry.get = [get](const PipelineParameters& p) -> ParameterValue { return get(p); };
  entry.set = [set](PipelineParameters& p, const ParameterValue& v) { set(p, std::get<std::string>(v)); };
  return entry;
}

std::vector<Entry> build_table() {
  using P = PipelineParameters;
  std::vector<Entry> t;
  t.push_back(choice("preset", "The paper's preset the other values start from; setting it resets them",
                     {"preset1", "preset2", "preset3"}, [](const P& p) { return p.preset; },
                     [](P& p, const std::string& v) {
                       const std::string prior = p.map.prior_file;  // read-only: a preset does not reset it
                       p = make_preset(v);
                       p.map.prior_file = prior;
                     }));
  t.push_back(field("sonar.enabled", &P::sonar, &SonarFilterParams::enabled, 0, 1,
                    "Remove pixels deeper than the sonar range plus margin"));
  t.push_back(field("sonar.margin_m", &P::sonar, &SonarFilterParams::margin_m, 0.0, 2.0,
                    "Depth kept beyond the sonar range, m (paper: 0.1)"));
  t.push_back(field("sonar.angle_gain", &P::sonar, &SonarFilterParams::angle_gain, 0.0, 10.0,
                    "Extra margin per unit of the last speckle's horizontal offset x = (u - cx)/fx, times the "
                    "range (0 = the paper's constant margin)"));
  t.push_back(field("sonar.max_age_s", &P::sonar, &SonarFilterParams::max_age_s, 0.001, 10.0,
                    "A sonar reading further than this from the frame stamp is not used, s"));
  t.push_back(field("roi.width", &P::roi, &RoiParams::width, 16, 4096, "Width of the centred speckle ROI, px"));
  t.push_back(field("roi.height", &P::roi, &RoiParams::height, 16, 4096, "Height of the centred speckle ROI, px"));
  t.push_back(field("roi.mount_pitch_deg", &P::roi, &RoiParams::mount_pitch_deg, -60.0, 60.0,
                    "The camera's mount pitch, positive nose down (the simulator's pitch_deg is positive up): the ROI "
                    "is centred on the row where a vertical pane's speckle lies, fy tan(pitch) above cy, deg"));
  t.push_back(choice("speckle.scale_mode",
                     "fixed: the paper's single kernel; sonar: the bank's scales near the radius law at the sonar "
                     "range (whole bank without a reading); multi: the whole bank",
                     {"fixed", "sonar", "multi"}, [](const P& p) { return std::string(scale_mode_name(p.speckle.scale_mode)); },
                     [](P& p, const std::string& v) { parse_scale_mode(v, p.speckle.scale_mode); }));
  t.push_back(field("speckle.radius_at_1m_px", &P::speckle, &SpeckleParams::radius_at_1m_px, 1.0, 500.0,
                    "Radius law: speckle radius of a pane 1 m away, px (glassfuse calibrate-speckle fits it)"));
  t.push_back(field("speckle.radius_exponent", &P::speckle, &SpeckleParams::radius_exponent, 0.0, 3.0,
                    "Radius law: the radius falls as range^-exponent (optics: 0.5-1)"));
  t.push_back(field("speckle.radius_tolerance", &P::speckle, &SpeckleParams::radius_tolerance, 1.0, 10.0,
                    "sonar mode: scales whose radius is within this factor of the law's at the sonar range are scored, "
                    "and a candidate's blob must be within it, widened by one bank step, of the law at its own distance"));
  t.push_back(field("speckle.min_radius_px", &P::speckle, &SpeckleParams::min_radius_px, 2.0, 200.0,
                    "Smallest speckle radius of the scale bank, px"));
  t.push_back(field("speckle.max_radius_px", &P::speckle, &SpeckleParams::max_radius_px, 2.0, 400.0,
                    "Largest speckle radius of the scale bank, px"));
  t.push_back(field("speckle.scales_per_octave", &P::speckle, &SpeckleParams::scales_per_octave, 1, 8,
                    "Scale bank spacing: radii step by 2^(1/scales_per_octave)"));
  t.push_back(field("speckle.kernel_fill", &P::speckle, &SpeckleParams::kernel_fill, 0.3, 1.0,
                    "Speckle radius / r_B a bank scale is sized for (the paper's 21 px kernel fits ~17 px)"));
  t.push_back(field("speckle.r_bright", &P::speckle, &SpeckleParams::r_bright, 1, 64,
                    "Radius of the bright-disk kernel K_B, px (paper: 21)"));
  t.push_back(field("speckle.r_in", &P::speckle, &SpeckleParams::r_in, 1, 63,
                    "Inner radius of the dark-ring kernel K_R, px (paper: 11)"));
  t.push_back(field("speckle.r_out", &P::speckle, &SpeckleParams::r_out, 2, 64,
                    "Outer radius of the dark-ring kernel K_R, px (paper: 21)"));
  t.push_back(field("speckle.score_min", &P::speckle, &SpeckleParams::score_min, 0.0, 1.0,
                    "Lowest response of a peak (paper: 0.3)"));
  t.push_back(field("speckle.score_max", &P::speckle, &SpeckleParams::score_max, 0.0, 1.0,
                    "Highest response of a peak (paper: 0.9)"));
  t.push_back(field("speckle.peak_radius", &P::speckle, &SpeckleParams::peak_radius, 1, 32,
                    "A peak is the maximum of a window of this half size, px"));
  t.push_back(field("speckle.max_candidates", &P::speckle, &SpeckleParams::max_candidates, 1, 256,
                    "Blobs measured per frame, the most isolated disk/ring pairs first"));
  t.push_back(field("cores.enabled", &P::cores, &CoreParams::enabled, 0, 1,
                    "Put a speckle's saturated core back before the kernels run (docs/pipeline.md, \"Saturated cores\")"));
  t.push_back(field("cores.use_amplitude", &P::cores, &CoreParams::use_amplitude, 0, 1,
                    "Read saturation from the frame's amplitude image when it has one"));
  t.push_back(field("cores.saturated_at", &P::cores, &CoreParams::saturated_at, 1, 65535,
                    "Amplitude counts at which a pixel is saturated (the driver's full scale)"));
  t.push_back(field("cores.max_radius_px", &P::cores, &CoreParams::max_radius_px, 4.0, 400.0,
                    "Depth only: a hole larger than a disk of this radius is no core, px"));
  t.push_back(field("cores.rim_agreement_m", &P::cores, &CoreParams::rim_agreement_m, 0.01, 2.0,
                    "Depth only: a hole is a core when its rim lies within this of the sonar range, m"));
  t.push_back(field("cores.min_pixels", &P::cores, &CoreParams::min_pixels, 1, 100000,
                    "A core of fewer pixels is no candidate of its own"));
  t.push_back(field("cores.min_hole_share", &P::cores, &CoreParams::min_hole_share, 0.0, 1.0,
                    "Depth only: a hole is a candidate of its own when its radius is this share of R or more"));
  t.push_back(field("cores.min_ring_fill", &P::cores, &CoreParams::min_ring_fill, 0.3, 1.0,
                    "A cored speckle's disk ends at the first ring with less than this share of returns"));
  t.push_back(field("cores.specular_contrast", &P::cores, &CoreParams::specular_contrast, 0.0, 1000.0,
                    "With amplitude: a speckle's brightest pixel over its returns' median amplitude, at least (0 = off)"));
  t.push_back(field("cores.halo_factor", &P::cores, &CoreParams::halo_factor, 1.0, 10.0,
                    "A cored speckle's disk may be up to this times the radius law's R (its halo)"));
  t.push_back(field("circularity.threshold", &P::circularity, &CircularityParams::threshold, 0.0, 1.0,
                    "Lowest 4 pi A / P^2 of a speckle (preset 3: 0.5, preset 2: 0.56)"));
  t.push_back(field("circularity.depth_band_m", &P::circularity, &CircularityParams::depth_band_m, 0.01, 2.0,
                    "Returns within this of the speckle depth belong to its blob, m"));
  t.push_back(field("circularity.patch_radius", &P::circularity, &CircularityParams::patch_radius, 4, 128,
                    "Half size of the patch segmented around a candidate, px"));
  t.push_back(field("circularity.close_fraction", &P::circularity, &CircularityParams::close_fraction, 0.0, 0.5,
                    "The blob is closed by this fraction of its kernel's radius before its outline is measured "
                    "(rim dropouts; 0 = the paper's raw outline)"));
  t.push_back(field("incidence.max_angle_deg", &P::incidence, &IncidenceParams::max_angle_deg, 0.0, 90.0,
                    "Largest angle between the plane of a speckle's returns and its ray, deg (a specular "
                    "spot faces the camera; 90 = off, the paper has no such check)"));
  t.push_back(field("incidence.min_returns", &P::incidence, &IncidenceParams::min_returns, 3, 100000,
                    "A blob with fewer returns is not measured and passes"));
  t.push_back(field("empty_space.threshold", &P::empty_space, &EmptySpaceParams::threshold, 0.0, 1.0,
                    "Highest filled ratio of the 8 rectangles around a speckle (preset 3: 0.3, preset 2: 0.07)"));
  t.push_back(field("empty_space.cell_scale", &P::empty_space, &EmptySpaceParams::cell_scale, 0.25, 8.0,
                    "Size of each rectangle relative to the speckle's bounding box"));
  t.push_back(field("empty_space.gap_px", &P::empty_space, &EmptySpaceParams::gap_px, 0, 32,
                    "Gap between the bounding box and the rectangles, px"));
  t.push_back(field("tracker.required_count", &P::tracker, &TrackerParams::required_count, 0, 10,
                    "A track is confirmed when its hits exceed this (paper: 1-3)"));
  t.push_back(field("tracker.max_age_s", &P::tracker, &TrackerParams::max_age_s, 0.0, 10.0,
                    "A track not seen for this long is dropped, s"));
  t.push_back(field("tracker.gate_px", &P::tracker, &TrackerParams::gate_px, 1.0, 640.0,
                    "Largest pixel distance between a detection and its track"));
  t.push_back(field("tracker.gate_depth_m", &P::tracker, &TrackerParams::gate_depth_m, 0.01, 10.0,
                    "Largest depth difference between a detection and its track, m"));
  t.push_back(field("tracker.max_tracks", &P::tracker, &TrackerParams::max_tracks, 1, 256, "Tracks kept at once"));
  t.push_back(field("tracker.sonar_agreement_m", &P::tracker, &TrackerParams::sonar_agreement_m, 0.0, 5.0,
                    "A speckle whose distance is within this of a fresh sonar range is confirmed at once; 0 = off (the paper)"));
  t.push_back(field("regions.min_area_px", &P::regions, &EmptyRegionParams::min_area_px, 1, 1 << 24,
                    "Smallest empty region that can be a pane, px"));
  t.push_back(field("regions.nms_overlap", &P::regions, &EmptyRegionParams::nms_overlap, 0.0, 1.0,
                    "Empty regions whose bounding boxes reach this IoU are merged"));
  t.push_back(field("regions.nms_min_fill", &P::regions, &EmptyRegionParams::nms_min_fill, 0.0, 1.0,
                    "Only empty regions filling this fraction of their bounding box are merged by the NMS "
                    "(a region wrapping around a framed pane is not a fragment of it)"));
  t.push_back(field("regions.probe_gap_px", &P::regions, &EmptyRegionParams::probe_gap_px, 1, 64,
                    "The pane region is read this far outside the speckle's bounding box, px"));
  t.push_back(field("plane_cut.enabled", &P::plane_cut, &PlaneCutParams::enabled, 0, 1,
                    "Grow a confirmed pane's region into pixels with no return or a return behind its plane "
                    "(false: the sonar-filtered validity map, the paper)"));
  t.push_back(field("plane_cut.margin_m", &P::plane_cut, &PlaneCutParams::margin_m, 0.0, 2.0,
                    "A return up to this far behind the pane's plane still bounds the pane, m"));
  t.push_back(field("plane_cut.max_range_m", &P::plane_cut, &PlaneCutParams::max_range_m, 0.1, 65.0,
                    "The pane is not extended where its plane lies beyond this (the ToF's range), m"));
  t.push_back(choice("reprojection.mode", "paper: speckle depth + horizontal gradient; plane: exact ray-plane depth",
                     {"paper", "plane"}, [](const P& p) { return std::string(fill_mode_name(p.reprojection.mode)); },
                     [](P& p, const std::string& v) { p.reprojection.mode = *parse_fill_mode(v); }));
  t.push_back(field("reprojection.gradient_gain", &P::reprojection, &ReprojectionParams::gradient_gain, 0.0, 10.0,
                    "paper mode: slope of the horizontal gradient relative to the plane's first-order slope"));
  t.push_back(field("reprojection.max_depth_m", &P::reprojection, &ReprojectionParams::max_depth_m, 0.1, 65.0,
                    "Fill depths beyond this are left empty, m"));
  t.push_back(field("reprojection.enclosed_returns", &P::reprojection, &ReprojectionParams::enclosed_returns, 0, 1,
                    "Returns the filled region encloses, on the pane's plane or at the speckle's range (its "
                    "scattered halo), are glass too (false: the paper fills empty pixels only)"));
  t.push_back(field("reprojection.enclosed_max_fill", &P::reprojection, &ReprojectionParams::enclosed_max_fill, 0.0, 1.0,
                    "An enclosed return is glass only where at most this share of its 5x5 neighbourhood returns "
                    "(a halo is sparse; a band or sticker on the pane is a surface)"));
  t.push_back(field("reprojection.halo_radius_factor", &P::reprojection, &ReprojectionParams::halo_radius_factor, 0.0, 20.0,
                    "Within this many blob radii of the speckle, an enclosed return at the speckle's range is its "
                    "halo however dense (0 = the sparse rule everywhere)"));
  t.push_back(field("reprojection.edge_spill_ratio", &P::reprojection, &ReprojectionParams::edge_spill_ratio, 0.0, 1.0,
                    "With the amplitude image: a return beside the fill, on the pane's plane, below this share of the "
                    "brightest return of its surface within 3 px is a mixed pixel mostly of glass (0 = off)"));
  t.push_back(field("reprojection.scatter_amplitude_ratio", &P::reprojection, &ReprojectionParams::scatter_amplitude_ratio,
                    0.0, 1.0,
                    "With the amplitude image: an enclosed return below this share of the fill's bounding returns' "
                    "amplitude (median) is stray light and glass; a return nearer than the pane keeps its depth (0 = off)"));
  t.push_back(field("map.enabled", &P::map, &MapParams::enabled, 0, 1,
                    "Remember confirmed panes in the world frame (needs poses) and fill them in later frames"));
  t.push_back(field("map.confirm_count", &P::map, &MapParams::confirm_count, 1, 100,
                    "Observations (frames with a speckle on the pane) before a pane is drawn"));
  t.push_back(field("map.angle_gate_deg", &P::map, &MapParams::angle_gate_deg, 0.1, 90.0,
                    "An observation merges into a pane whose normal lies within this angle, deg"));
  t.push_back(field("map.distance_gate_m", &P::map, &MapParams::distance_gate_m, 0.001, 5.0,
                    "...whose plane passes within this of the observation's centre, m"));
  t.push_back(field("map.overlap_margin_m", &P::map, &MapParams::overlap_margin_m, 0.0, 5.0,
                    "...and whose extent, grown by this, overlaps the observation's, m"));
  t.push_back(field("map.max_pose_age_s", &P::map, &MapParams::max_pose_age_s, 0.0, 10.0,
                    "A pose further than this from the frame stamp is not used (the frame is processed "
                    "without the map), s"));
  t.push_back(field("map.depth_margin_m", &P::map, &MapParams::depth_margin_m, 0.0, 2.0,
                    "A return nearer than a mapped pane by more than this blocks its fill and counts "
                    "against it; farther by more is seen through the glass, m"));
  t.push_back(field("map.contradiction_fraction", &P::map, &MapParams::contradiction_fraction, 0.01, 1.0,
                    "A frame contradicts a pane when this share of its drawn pixels is blocked"));
  t.push_back(field("map.drop_count", &P::map, &MapParams::drop_count, 1, 1000,
                    "Consecutive contradicting frames that drop a pane"));
  t.push_back(field("map.min_view_pixels", &P::map, &MapParams::min_view_pixels, 1, 1 << 24,
                    "A pane covering fewer pixels in a frame is not judged by that frame, px"));
  t.push_back(field("map.max_depth_m", &P::map, &MapParams::max_depth_m, 0.1, 65.0,
                    "Mapped panes are drawn up to this depth (the ToF's range), m"));
  t.push_back(field("map.max_panes", &P::map, &MapParams::max_panes, 1, 4096,
                    "Panes kept; a new one beyond this evicts the stalest (tentative first)"));
  t.push_back(field("map.tentative_max_age_s", &P::map, &MapParams::tentative_max_age_s, 0.0, 3600.0,
                    "A tentative pane not seen again for this long is forgotten, s"));
  t.push_back(field("map.max_weight", &P::map, &MapParams::max_weight, 1.0, 1e6,
                    "Cap on a pane's observation weight, so it keeps following slow pose drift"));
  t.push_back(field("map.parallax_min_deg", &P::map, &MapParams::parallax_min_deg, 0.0, 45.0,
                    "The parallax test: once a pane's speckles were seen from viewpoints this far apart "
                    "(the angle at its first spot), a speckle whose world direction turned by more than half "
                    "that angle is a diffuse thing at a fixed place, not a specular spot; two such refute the "
                    "pane (0 = off), deg"));
  t.push_back(field("map.parallax_drift_deg_per_m", &P::map, &MapParams::parallax_drift_deg_per_m, 0.0, 90.0,
                    "The parallax test's allowance for odometry's orientation drift: a diffuse vote needs this much "
                    "more turn per metre between the two viewpoints, deg/m"));
  t.push_back(field("map.parallax_horizon_m", &P::map, &MapParams::parallax_horizon_m, 0.0, 100.0,
                    "A pane waits for the parallax test's vote before it is confirmed while, at the rate its speckles' "
                    "viewpoints have subtended angle so far, map.parallax_min_deg would come within this much flight "
                    "(0 = no wait), m"));
  t.push_back(field("map.parallax_position_noise_m", &P::map, &MapParams::parallax_position_noise_m, 0.0, 1.0,
                    "The poses' frame-to-frame position noise: map.parallax_horizon_m reads the rate of subtended angle "
                    "only from viewpoints far enough apart that this noise moves it by at most half the rate it tells "
                    "apart (0 = from any baseline past a hover's 5 cm), m"));
  t.push_back(field("map.sonar_half_angle_deg", &P::map, &MapParams::sonar_half_angle_deg, 0.0, 45.0,
                    "The sonar's beam half-angle: a pane facing it within this and filling the beam that a fresh "
                    "echo passes by more than map.depth_margin_m + 5 % is not drawn and counts against it, and a "
                    "wall opening holding the beam that the echo passes is not filled (0 = no sonar check), deg"));
  t.push_back(field("map.fill_openings", &P::map, &MapParams::fill_openings, 0, 1,
                    "Fill and map the openings a confirmed pane's wall encloses (below and above too), before any "
                    "speckle shows on them"));
  t.push_back(field("map.opening_rim_fraction", &P::map, &MapParams::opening_rim_fraction, 0.05, 1.0,
                    "Share of an opening's rim, and of its columns (closed below and above), that must be the wall's "
                    "returns at its plane"));
  t.push_back(field("map.opening_max_incidence_deg", &P::map, &MapParams::opening_max_incidence_deg, 0.0, 89.0,
                    "A wall is searched for openings only where it is seen within this incidence, deg"));
  t.push_back(field("map.publish_period_s", &P::map, &MapParams::publish_period_s, 0.05, 3600.0,
                    "The node publishes the map this often, and when a pane is confirmed or dropped, s"));
  t.push_back(field("map.reset", &P::map, &MapParams::reset, 0, 1,
                    "Set true to clear the map, prior panes included (a trigger: it reads false again)"));
  // Read-only: a path set remotely would let any caller probe the node's files (docs/security.md).
  Entry prior = choice("map.prior_file",
                       "A map.yaml of an earlier flight (glassfuse record/process) whose confirmed panes the map "
                       "starts from; loaded at start (a bad file refuses the start); \"\" = none. Fixed at start",
                       {}, [](const P& p) { return p.map.prior_file; },
                       [](P& p, const std::string& v) { p.map.prior_file = v; });
  prior.descriptor.read_only = true;
  t.push_back(prior);
  return t;
}

const std::vector<Entry>& table() {
  static const std::vector<Entry> entries = build_table();
  return entries;
}

const Entry* find_entry(const std::string& name) {
  for (const Entry& e : table()) {
    if (e.descriptor.name == name) return &e;
  }
  return nullptr;
}

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

const char* parameter_type_name(ParameterType type) {
  switch (type) {
    case ParameterType::kBool: return "bool";
    case ParameterType::kInteger: return "integer";
    case ParameterType::kDouble: return "double";
    case ParameterType::kString: return "string";
  }
  return "unknown";
}

std::string to_string(const ParameterValue& value) {
  if (std::holds_alternative<bool>(value)) return std::get<bool>(value) ? "true" : "false";
  if (std::holds_alternative<int64_t>(value)) return std::to_string(std::get<int64_t>(value));
  if (std::holds_alternative<double>(value)) return format_number(std::get<double>(value));
  return std::get<std::string>(value);
}

const std::vector<ParameterDescriptor>& pipeline_parameter_descriptors() {
  static const std::vector<ParameterDescriptor> descriptors = [] {
    std::vector<ParameterDescriptor> out;
    for (const Entry& e : table()) out.push_back(e.descriptor);
    return out;
  }();
  return descriptors;
}

namespace {

// "speckle.r_inn: no such parameter; did you mean 'speckle.r_in'?"
ParameterError no_such_parameter(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& d : pipeline_parameter_descriptors()) names.push_back(d.name);
  return ParameterError(name, "no such parameter" + did_you_mean(name, names));
}

}  // namespace

const ParameterDescriptor* find_pipeline_parameter(const std::string& name) {
  const Entry* entry = find_entry(name);
  return entry ? &entry->descriptor : nullptr;
}

ParameterValue get_parameter(const PipelineParameters& params, const std::string& name) {
  const Entry* entry = find_entry(name);
  if (entry == nullptr) throw no_such_parameter(name);
  return entry->get(params);
}

ParameterValue check_value(const ParameterDescriptor& d, const ParameterValue& value) {
  const std::string shown = to_string(value);
  auto wrong_type = [&] {
    const char* article = d.type == ParameterType::kInteger ? "an " : "a ";  // "an integer"
    return ParameterError(d.name, "'" + shown + "' is not " + article + parameter_type_name(d.type));
  };
  switch (d.type) {
    case ParameterType::kBool:
      if (!std::holds_alternative<bool>(value)) throw wrong_type();
      return value;
    case ParameterType::kString: {
      if (!std::holds_alternative<std::string>(value)) throw wrong_type();
      if (!d.choices.empty()) {
        bool allowed = false;
        std::string list;
        for (const auto& c : d.choices) {
          allowed = allowed || c == shown;
          list += (list.empty() ? "" : ", ") + c;
        }
        if (!allowed) throw ParameterError(d.name, "'" + shown + "' is not one of: " + list);
      }
      return value;
    }
    case ParameterType::kInteger:
    case ParameterType::kDouble: {
      double number;
      ParameterValue out;
      if (std::holds_alternative<int64_t>(value)) {
        number = static_cast<double>(std::get<int64_t>(value));
        out = d.type == ParameterType::kInteger ? value : ParameterValue(number);
      } else if (std::holds_alternative<double>(value) && d.type == ParameterType::kDouble) {
        number = std::get<double>(value);
        out = value;
      } else {
        throw wrong_type();
      }
      if (!std::isfinite(number) || (d.has_range && (number < d.min || number > d.max))) {
        throw ParameterError(d.name, shown + " is outside [" + format_number(d.min) + ", " + format_number(d.max) + "]");
      }
      return out;
    }
  }
  throw wrong_type();
}

PipelineParameters apply_parameters(const PipelineParameters& base, const std::vector<ParameterAssignment>& batch,
                                    ReadOnly read_only) {
  PipelineParameters out = base;
  // The preset first: it replaces everything, the rest of the batch then adjusts it.
  for (const auto& a : batch) {
    if (a.name == "preset") find_entry("preset")->set(out, check_value(find_entry("preset")->descriptor, a.value));
  }
  for (const auto& a : batch) {
    if (a.name == "preset") continue;
    const Entry* entry = find_entry(a.name);
    if (entry == nullptr) throw no_such_parameter(a.name);
    if (entry->descriptor.read_only && read_only == ReadOnly::kRefuse) {
      throw ParameterError(a.name, "is read-only (a start-up option: the parameter file or the command line)");
    }
    entry->set(out, check_value(entry->descriptor, a.value));
  }
  validate(out);
  return out;
}

}  // namespace glassfuse
