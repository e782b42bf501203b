#include "glassfuse/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "glassfuse/errors.hpp"
#include "glassfuse/mat_buffer.hpp"
#include "glassfuse/mask_row_span.hpp"
#include "glassfuse/median.hpp"
#include "glassfuse/pixel_bounds.hpp"
#include "glassfuse/roi.hpp"
#include "glassfuse/simd_clones.hpp"
#include "glassfuse/speckle_size.hpp"

namespace glassfuse {

namespace {

using Clock = std::chrono::steady_clock;
double micros_since(Clock::time_point& mark) {
  const auto now = Clock::now();
  const double us = std::chrono::duration<double, std::micro>(now - mark).count();
  mark = now;
  return us;
}

// The row loops below read their bounds into locals and mark their pointers __restrict: a store
// through a byte pointer may alias anything, so GCC would otherwise reload `cols` from the Mat on
// every pixel and not vectorise the loop (a scalar loop at 0.2 ms per frame for the validity map).
// Returns whether any pixel has a return: the metres are never negative nor NaN, so this is
// cv::countNonZero(metric) > 0 without a second pass over the frame.
template <class T>
bool to_metres(const cv::Mat& raw, cv::Mat& metric) {
  const int cols = raw.cols;
  int any = 0;
  for (int y = 0; y < raw.rows; ++y) {
    const T* __restrict in = raw.ptr<T>(y);
    float* __restrict out = metric.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      out[x] = DepthTraits<T>::to_metres(in[x]);
      any |= out[x] > 0.f;
    }
  }
  return any != 0;
}

template <class T>
void write_filled(const cv::Mat& mask, const cv::Mat& fill, cv::Mat fused) {
  const int cols = fused.cols;
  for (int y = 0; y < fused.rows; ++y) {
    const uint8_t* __restrict m = mask.ptr<uint8_t>(y);
    const float* __restrict f = fill.ptr<float>(y);
    T* __restrict out = fused.ptr<T>(y);
    // A select rather than a branch, and the value computed for every pixel (a conditional
    // float conversion is control flow to GCC), so the row vectorises.
    for (int x = 0; x < cols; ++x) {
      const T filled = DepthTraits<T>::from_metres(f[x]);
      out[x] = m[x] != 0 ? filled : out[x];
    }
  }
}

// The pane's depth `z` (for pixels x0..x1-1) goes into the pixels of the run that have none yet:
// mask 255, fill z. Returns how many, and the first and last of them. Selects, a count and min/max
// by arithmetic rather than branches (GCC takes a select inside a min/max for control flow), so the
// run vectorises (file-local, as inlined into the fill it did not, and so its AVX2 clone links).
GLASSFUSE_SIMD_CLONES int take_run(const float* __restrict z, int x0, int x1, uint8_t* __restrict mask, float* __restrict fill,
             int& lowest, int& highest) {
  z -= x0;
  int taken = 0, low = x1, past_high = 0;
  for (int x = x0; x < x1; ++x) {
    const float zx = z[x];
    const uint8_t m = mask[x];
    const bool take = (m == 0) & !(zx <= 0.f);
    mask[x] = take ? uint8_t{255} : m;
    fill[x] = take ? zx : fill[x];
    const int t = take;
    taken += t;
    low = std::min(low, x + (1 - t) * x1);  // x1 when not taken: beyond every x
    past_high = std::max(past_high, t * (x + 1));
  }
  lowest = low;
  highest = past_high - 1;
  return taken;
}

// The point lies within the blob's speckle radius of its centroid.
bool within_speckle(const SpeckleBlob& blob, cv::Point2f point) {
  const cv::Point2f d = point - blob.centroid;
  const double r = speckle_radius_px(blob);
  return d.x * d.x + d.y * d.y <= r * r;
}

// The pair lies within an island a kernel at least its size has measured: the same blob again. Only
// an island (a blob that ends inside its patch) is round enough for its radius to say where it is,
// and only a larger kernel's measure stands for a smaller one's (a small kernel's patch and closing
// may cut a large speckle short; then its centre pair must still be measured).
bool inside_measured_island(const std::vector<CandidateRecord>& measured, const SpeckleCandidate& pair) {
  for (const CandidateRecord& m : measured) {
    // A cored speckle's disk was measured about its core, whatever kernel would have found it.
    if (!m.blob.found || m.blob.runs_out_of_patch || (!m.from_core && m.kernel_radius < pair.kernel_radius)) continue;
    if (within_speckle(m.blob, pair.pixel)) return true;
  }
  return false;
}

// Two blobs of one speckle: the same box, or a centre within the other's radius (a pane has one
// normal, so one specular spot; a kernel pair beside a saturated core measures the core's halo
// again, at another mean depth, and its plane would cut another region).
bool same_speckle(const SpeckleBlob& kept, const SpeckleBlob& blob) {
  return kept.bbox == blob.bbox || within_speckle(kept, blob.centroid) || within_speckle(blob, kept.centroid);
}

}  // namespace

const char* candidate_outcome_name(CandidateOutcome outcome) {
  switch (outcome) {
    case CandidateOutcome::kNoBlob: return "no_blob";
    case CandidateOutcome::kNotIsland: return "not_island";
    case CandidateOutcome::kWrongSize: return "wrong_size";
    case CandidateOutcome::kNotCircular: return "not_circular";
    case CandidateOutcome::kNotSpecular: return "not_specular";
    case CandidateOutcome::kOblique: return "oblique";
    case CandidateOutcome::kNotEmpty: return "not_empty";
    case CandidateOutcome::kTentative: return "tentative";
    case CandidateOutcome::kConfirmed: return "confirmed";
    case CandidateOutcome::kNoRegion: return "no_region";
  }
  return "unknown";
}

const char* detection_source_name(DetectionSource source) {
  return source == DetectionSource::kMap ? "map" : "speckle";
}

Pipeline::Pipeline(const PipelineParameters& params) { set_parameters(params); }

void Pipeline::set_parameters(const PipelineParameters& params) {
  validate(params);
  params_ = params;
  detector_ = ScaledSpeckleDetector(params.speckle);
  cores_ = SpeckleCores(params.cores);
  const bool measure_refused = circularity_.measures_refused_blobs();  // a setting of the pipeline's, kept
  circularity_ = CircularityCheck(params.circularity);
  circularity_.set_measure_refused_blobs(measure_refused);
  empty_space_ = EmptySpaceCheck(params.empty_space);
  tracker_.set_params(params.tracker);
  regions_ = EmptyRegionSegmenter(params.regions);
  // Up to the budget of blobs a frame, so that no frame allocates.
  const size_t budget = static_cast<size_t>(params.speckle.max_candidates);
  tracker_.reserve_observations(budget);
  result_.detections.reserve(budget);
  result_.candidates.reserve(budget);
  observations_.reserve(budget);
  observation_candidate_.reserve(budget);
  ranked_.reserve(SpeckleDetector::kMaxPairs);
  blob_amplitudes_.reserve(64 * 1024);  // a blob's box of up to 256 x 256 returns without a reallocation
  spilled_.reserve(16 * 1024);  // a pane's rim of mixed pixels at close range, without a reallocation
}

void Pipeline::reset() {
  tracker_.reset();
  last_stamp_ns_.reset();
  last_speckle_x_.reset();
}

void Pipeline::check_input(const DepthFrameView& frame) const {
  if (frame.depth.empty()) throw InputError(InputErrorCode::kEmptyImage, "depth image is empty");
  if (frame.depth.type() != CV_16UC1 && frame.depth.type() != CV_32FC1) {
    throw InputError(InputErrorCode::kUnsupportedEncoding,
                     "depth image must be 16UC1 (mm) or 32FC1 (m), got OpenCV type " + std::to_string(frame.depth.type()));
  }
  const auto& k = frame.intrinsics;
  if (!(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0 && k.fy > 0 && std::isfinite(k.cx) &&
        std::isfinite(k.cy))) {
    throw InputError(InputErrorCode::kBadIntrinsics, "intrinsics need finite fx, fy > 0 and finite cx, cy");
  }
}

double Pipeline::speckle_offset_x(const CameraIntrinsics&) const { return last_speckle_x_.value_or(0.0); }

const PipelineResult& Pipeline::process(const DepthFrameView& frame, const std::optional<SonarReading>& sonar) {
  check_input(frame);
  unfiltered_current_ = false;
  auto mark = Clock::now();
  const auto start = mark;
  PipelineResult& r = result_;
  r.detections.clear();
  r.candidates.clear();
  r.tracker_reset = false;
  r.timings = {};

  // A stamp going backwards (a looped replay, a restarted driver) invalidates every track.
  if (last_stamp_ns_ && frame.stamp_ns < *last_stamp_ns_) {
    tracker_.reset();
    last_speckle_x_.reset();
    r.tracker_reset = true;
  }
  last_stamp_ns_ = frame.stamp_ns;
  if (last_speckle_x_ && frame.stamp_ns - last_speckle_stamp_ns_ > static_cast<int64_t>(params_.tracker.max_age_s * 1e9)) {
    last_speckle_x_.reset();
  }

  const cv::Mat& raw = frame.depth;
  metric_.create(raw.size(), CV_32FC1);
  r.valid_pixels = raw.type() == CV_16UC1 ? to_metres<uint16_t>(raw, metric_) : to_metres<float>(raw, metric_);
  r.timings.convert_us = micros_since(mark);

  r.sonar = assess_sonar(sonar, frame.stamp_ns, params_.sonar);
  r.sonar_range_m = r.sonar == SonarStatus::kUsed ? sonar->range_m : 0.0;
  r.sonar_age_s = r.sonar == SonarStatus::kUsed ? sonar_age_s(*sonar, frame.stamp_ns) : 0.0;
  r.sonar_cutoff_m = 0;
  r.filtered_pixels = 0;
  if (r.sonar == SonarStatus::kUsed) {
    r.sonar_cutoff_m = sonar_cutoff_m(sonar->range_m, speckle_offset_x(frame.intrinsics), params_.sonar);
    r.filtered_pixels = apply_sonar_filter(metric_, r.sonar_cutoff_m);
  }
  valid_.create(raw.size(), CV_8UC1);
  const int cols = raw.cols;
  for (int y = 0; y < raw.rows; ++y) {
    const float* __restrict m = metric_.ptr<float>(y);
    uint8_t* __restrict v = valid_.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) v[x] = m[x] > 0.f ? 1 : 0;
  }
  r.timings.sonar_us = micros_since(mark);

  // Candidates, then circularity and empty space per candidate.
  observations_.clear();
  observation_candidate_.clear();
  // The kernels are sized by the sonar range whenever a fresh, valid reading exists, whether or
  // not the depth filter is on (that is a separate choice: preset 1 sizes but does not filter).
  SonarFilterParams sizing = params_.sonar;
  sizing.enabled = true;
  std::optional<double> sizing_range;
  if (assess_sonar(sonar, frame.stamp_ns, sizing) == SonarStatus::kUsed) sizing_range = sonar->range_m;
  r.expected_radius_px = sizing_range ? expected_speckle_radius_px(params_.speckle, *sizing_range) : 0.0;
  r.scales_scored = 0;
  r.amplitude = assess_amplitude(frame.amplitude, raw.size(), params_.cores.use_amplitude);
  amplitude_ = r.amplitude == AmplitudeStatus::kUsed ? frame.amplitude : cv::Mat();
  r.core_pixels = 0;
  if (r.valid_pixels) {
    const cv::Rect roi = speckle_roi(raw.size(), frame.intrinsics, params_.roi);
    if (params_.cores.enabled) {
      // A core lies inside its speckle: no hole larger than the size check's bound is one.
      const double bound = r.expected_radius_px * params_.speckle.radius_tolerance * speckle_bank_step(params_.speckle);
      r.core_pixels = cores_.find(valid_, metric_, amplitude_, roi, sizing_range,
                                  bound, detection_valid_, core_);
    }
    const cv::Mat& detection_map = params_.cores.enabled ? detection_valid_ : valid_;
    const auto& pairs = detector_.detect(detection_map, roi, sizing_range);
    r.scales_scored = static_cast<int>(detector_.active_scales().size());
    empty_space_.prepare(valid_);
    // Straight edges (frames, mullions) give many disk/ring pairs; a speckle floats in empty space.
    // Verify the most isolated pairs first: the filled ratio around the kernel-sized box is O(1).
    ranked_.clear();
    for (size_t i = 0; i < pairs.size(); ++i) {
      const int rb = pairs[i].kernel_radius;
      const cv::Rect box(cvRound(pairs[i].pixel.x) - rb, cvRound(pairs[i].pixel.y) - rb, 2 * rb + 1, 2 * rb + 1);
      ranked_.push_back({empty_space_.filled_ratio(box), i});
    }
    std::sort(ranked_.begin(), ranked_.end());
    r.timings.speckle_us = micros_since(mark);
    const size_t budget = static_cast<size_t>(params_.speckle.max_candidates);
    auto admit = [&](CandidateRecord& record) {
      // Two candidates on one blob are one observation (the skip below does not catch a larger
      // kernel measuring, after a smaller one, the same blob: its measure is kept, not merged).
      bool duplicate = false;
      for (int index : observation_candidate_) duplicate = duplicate || same_speckle(r.candidates[static_cast<size_t>(index)].blob, record.blob);
      if (record.outcome == CandidateOutcome::kTentative && !duplicate) {
        // The sonar measures the nearest surface in its cone. A specular speckle lies on the pane's
        // normal through the camera, so the pane's distance (|offset| of its plane) is the speckle's.
        const double distance =
            std::abs(pane_from_speckle(record.blob.centroid, record.blob.depth_m, frame.intrinsics).offset);
        const bool sonar_agrees = sizing_range && std::abs(distance - *sizing_range) <= params_.tracker.sonar_agreement_m;
        observations_.push_back({record.blob.centroid, record.blob.depth_m, sonar_agrees});
        observation_candidate_.push_back(static_cast<int>(r.candidates.size()));
      }
      r.candidates.push_back(record);
    };
    // A saturated core is a candidate of its own, first: its halo may be any size (it need not fit
    // a kernel), and the pairs on its rim are then skipped as the same island.
    // A hole (no amplitude) must be round and a real share of the speckle's radius: a halo's rim and
    // a frame have dropouts.
    const bool saturation_seen = r.amplitude == AmplitudeStatus::kUsed;
    const double min_hole_radius = params_.cores.min_hole_share * r.expected_radius_px;
    // At most half the budget: a scene of many saturated specks (lamps, chrome) leaves room for pairs.
    for (const CoreBlob& core : cores_.blobs()) {
      if (r.candidates.size() >= (budget + 1) / 2) break;
      if (!saturation_seen && (core.area < M_PI * min_hole_radius * min_hole_radius || !core.round())) continue;
      CandidateRecord record;
      record.from_core = true;
      record.pixel = core.centroid;
      const double radius = r.expected_radius_px > 0 ? r.expected_radius_px : std::sqrt(core.area / M_PI);
      record.kernel_radius = std::max(1, static_cast<int>(std::lround(radius / params_.speckle.kernel_fill)));
      judge_cored(record, frame.intrinsics);
      admit(record);
    }
    for (size_t k = 0; k < ranked_.size() && r.candidates.size() < budget; ++k) {
      const SpeckleCandidate& c = pairs[ranked_[k].second];
      // A pair inside an island already measured is that blob again (a small kernel on a cored
      // speckle's rim): it is not measured twice and does not spend the budget.
      if (inside_measured_island(r.candidates, c)) continue;
      CandidateRecord record;
      record.pixel = c.pixel;
      record.disk_score = c.disk_score;
      record.ring_score = c.ring_score;
      record.kernel_radius = c.kernel_radius;
      judge(record, frame.intrinsics);
      admit(record);
    }
  }
  const std::vector<int>& assignment = tracker_.update(observations_, frame.stamp_ns);
  r.timings.verify_us = micros_since(mark);

  // Confirmed speckles: find their empty regions and fill them with the pane.
  r.mask.create(raw.size(), CV_8UC1);
  set_zero(r.mask);
  fill_.create(raw.size(), CV_32FC1);
  bool segmented = false;
  bool unfiltered_ready = false;  // the raw frame in metres, converted only if a speckle is confirmed
  for (size_t o = 0; o < observations_.size(); ++o) {
    if (assignment[o] < 0) continue;
    const Track& track = tracker_.tracks()[static_cast<size_t>(assignment[o])];
    CandidateRecord& record = r.candidates[static_cast<size_t>(observation_candidate_[o])];
    if (!track.confirmed) continue;
    // Each pane bounds its own region by its plane, so each confirmed speckle segments anew (the
    // plane differs); without the cut one segmentation of the filtered map serves them all.
    if (!segmented || params_.plane_cut.enabled) {
      // The sonar filter only zeroes pixels: when it removed none, metric_ is the unfiltered frame.
      if (!unfiltered_ready && r.filtered_pixels > 0) {
        unfiltered_ready = true;
        unfiltered_current_ = true;
        unfiltered_.create(raw.size(), CV_32FC1);
        if (raw.type() == CV_16UC1) to_metres<uint16_t>(raw, unfiltered_);
        else to_metres<float>(raw, unfiltered_);
      }
      plane_bounded_occupancy(r.filtered_pixels > 0 ? unfiltered_ : metric_, valid_, record.blob.centroid, record.blob.depth_m, frame.intrinsics,
                              params_.plane_cut, occupied_);
      regions_.segment(occupied_);
      segmented = true;
      r.timings.regions_us += micros_since(mark);
    }
    const int region = regions_.region_around(record.blob.bbox);
    if (region < 0) {
      record.outcome = CandidateOutcome::kNoRegion;
      continue;
    }
    record.outcome = CandidateOutcome::kConfirmed;
    GlassDetection detection;
    detection.pixel = record.blob.centroid;
    detection.depth_m = record.blob.depth_m;
    detection.plane = pane_from_speckle(detection.pixel, detection.depth_m, frame.intrinsics);
    detection.track_id = track.id;
    detection.hits = track.hits;
    detection.circularity = record.blob.circularity;
    detection.empty_ratio = record.empty_ratio;
    fill_region(detection, record.blob, region, frame.intrinsics, detection);
    r.detections.push_back(detection);
    if (r.detections.size() == 1) {
      last_speckle_x_ = (detection.pixel.x - frame.intrinsics.cx) / frame.intrinsics.fx;
      last_speckle_stamp_ns_ = frame.stamp_ns;
    }
  }
  r.timings.fill_us = micros_since(mark);
  write_fused(raw);
  r.timings.total_us = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  return r;
}

int Pipeline::patch_radius(int kernel_radius) const {
  // The patch keeps the paper's 2 r_B around the kernel that found the candidate.
  return std::max(params_.circularity.patch_radius, 2 * kernel_radius);
}

void Pipeline::measure_blob(CandidateRecord& record, const cv::Mat& core) {
  const int close = static_cast<int>(std::lround(params_.circularity.close_fraction * record.kernel_radius));
  record.blob = circularity_.measure(metric_, record.pixel, patch_radius(record.kernel_radius), close, core);
}

void Pipeline::judge(CandidateRecord& record, const CameraIntrinsics& intrinsics) {
  measure_blob(record, cv::Mat());
  if (!record.blob.found) {
    record.outcome = CandidateOutcome::kNoBlob;
  } else if (record.blob.runs_out_of_patch) {
    record.outcome = CandidateOutcome::kNotIsland;
  } else if (!speckle_size_follows_law(record.blob, intrinsics, params_.speckle)) {
    record.outcome = CandidateOutcome::kWrongSize;
  } else {
    judge_shape(record, intrinsics, record.blob.bbox);
  }
}

void Pipeline::judge_cored(CandidateRecord& record, const CameraIntrinsics& intrinsics) {
  measure_blob(record, core_);
  const int patch = patch_radius(record.kernel_radius);
  if (!record.blob.found) {
    record.outcome = CandidateOutcome::kNoBlob;
    return;
  }
  // The disk about the core, out to the largest halo the size check admits at the blob's distance.
  const double expected = expected_speckle_radius_px(params_.speckle, speckle_distance_m(record.blob, intrinsics));
  // Never past the image's diagonal (a tiny depth would make the law's R enormous).
  const double diagonal = std::hypot(metric_.cols, metric_.rows);
  const int reach = static_cast<int>(std::ceil(std::min(diagonal, std::max<double>(patch, 1.25 * params_.cores.halo_factor * expected))));
  record.disk = cored_disk_.measure(metric_, core_, record.pixel, record.blob.depth_m,
                                    static_cast<float>(params_.circularity.depth_band_m), reach, params_.cores.min_ring_fill);
  if (!record.disk.found) {
    record.outcome = CandidateOutcome::kNoBlob;
    return;
  }
  // The disk stands for the blob: its centre, size and box (the halo beyond it, and the frame it
  // may touch, are not the speckle). Its roundness is the outline of the blob inside the disk.
  SpeckleBlob& blob = record.blob;
  blob.centroid = record.disk.centre;
  blob.bbox = record.disk.bbox;
  blob.area_px = static_cast<float>(M_PI * record.disk.radius_px * record.disk.radius_px);
  blob.circularity = static_cast<float>(
      circularity_.disk_circularity(metric_, core_, record.disk.centre, record.disk.radius_px, blob.depth_m));
  blob.runs_out_of_patch = record.disk.reaches_limit;
  const double tolerance = params_.speckle.radius_tolerance * speckle_bank_step(params_.speckle);
  const bool judge_size = params_.speckle.scale_mode == ScaleMode::kSonar;
  if (blob.runs_out_of_patch) {
    record.outcome = CandidateOutcome::kNotIsland;
  } else if (judge_size && (record.disk.radius_px < expected / tolerance ||
                            record.disk.radius_px > expected * std::max(tolerance, params_.cores.halo_factor))) {
    record.outcome = CandidateOutcome::kWrongSize;
  } else {
    // It floats in empty space beyond its halo's fringe, not beyond the disk.
    judge_shape(record, intrinsics, record.disk.fringe_bbox);
  }
}

void Pipeline::judge_shape(CandidateRecord& record, const CameraIntrinsics& intrinsics, const cv::Rect& surrounded) {
  if (!circularity_.passes(record.blob)) {
    record.outcome = CandidateOutcome::kNotCircular;
  } else if (!looks_specular(record.blob)) {
    record.outcome = CandidateOutcome::kNotSpecular;
  } else {
    judge_surroundings(record, intrinsics, surrounded);
  }
}

bool Pipeline::looks_specular(const SpeckleBlob& blob) {
  // A saturated core is the sensor's own word that the return is specular (a diffuse surface
  // saturates only where a white one is closer than white_saturation_range: not a floating blob).
  if (amplitude_.empty() || !(params_.cores.specular_contrast > 0) || blob.core_pixels > 0) return true;
  const float band = static_cast<float>(params_.circularity.depth_band_m);
  const uint16_t saturated = saturation_level(params_.cores);
  uint16_t brightest = 0;
  blob_amplitudes_.clear();
  for (int y = blob.bbox.y; y < blob.bbox.br().y; ++y) {
    const uint16_t* a = amplitude_.ptr<uint16_t>(y);
    const float* m = metric_.ptr<float>(y);
    for (int x = blob.bbox.x; x < blob.bbox.br().x; ++x) {
      const bool returned = (m[x] > 0.f) & (std::abs(m[x] - blob.depth_m) <= band);
      if (!returned && m[x] > 0.f) continue;  // another surface's return
      if (a[x] >= saturated) return true;     // saturated: the sensor's own word (core or ring)
      brightest = std::max(brightest, a[x]);
      if (returned) blob_amplitudes_.push_back(a[x]);
    }
  }
  if (blob_amplitudes_.empty()) return brightest > 0;
  return brightest >= params_.cores.specular_contrast * std::max<double>(1.0, median_in_place(blob_amplitudes_));
}

void Pipeline::judge_surroundings(CandidateRecord& record, const CameraIntrinsics& intrinsics, const cv::Rect& surrounded) {
  record.incidence = measure_incidence(metric_, record.blob, params_.circularity.depth_band_m, intrinsics, params_.incidence);
  if (!incidence_passes(record.incidence, params_.incidence)) {
    record.outcome = CandidateOutcome::kOblique;
    return;
  }
  record.empty_ratio = static_cast<float>(empty_space_.filled_ratio(surrounded));
  record.outcome = empty_space_.passes(record.empty_ratio) ? CandidateOutcome::kTentative : CandidateOutcome::kNotEmpty;
}

void Pipeline::fill_region(const GlassDetection& detection, const SpeckleBlob& speckle, int region,
                           const CameraIntrinsics& intrinsics, GlassDetection& out) {
  const PaneDepth pane(detection.pixel, detection.depth_m, intrinsics, params_.reprojection);
  uint32_t filled = 0;
  PixelBounds bounds;
  // Counts each pixel once: the speckle's empty core is also part of the region.
  auto mark_glass = [&](int x, int y) {
    if (result_.mask.at<uint8_t>(y, x) != 0) return;
    const float z = pane.at(x, y);
    if (z <= 0.f) return;
    result_.mask.at<uint8_t>(y, x) = 255;
    fill_.at<float>(y, x) = z;
    ++filled;
    bounds.add(x, y);
  };
  // Run by run of the region's components: the pane's depth for a whole run at once, then the
  // pixels not yet filled take it.
  const cv::Rect box = regions_.region_box(region);
  const RunLabels& runs = regions_.runs();
  span_depth_.resize(static_cast<size_t>(result_.mask.cols));
  for (int y = box.y; y < box.br().y; ++y) {
    uint8_t* m = result_.mask.ptr<uint8_t>(y);
    float* f = fill_.ptr<float>(y);
    int first = -1, last = -1;
    for (int i = runs.row_begin(y); i < runs.row_begin(y + 1); ++i) {
      const RunLabels::Run& run = runs.runs()[static_cast<size_t>(i)];
      if (!regions_.in_region(run.label, region)) continue;
      pane.span(y, run.x0, run.x1, span_depth_.data());
      int lowest = 0, highest = -1;
      const int taken = take_run(span_depth_.data(), run.x0, run.x1, m, f, lowest, highest);
      filled += static_cast<uint32_t>(taken);
      if (taken > 0) {
        if (first < 0) first = lowest;
        last = highest;
      }
    }
    if (first >= 0) bounds.add_span(y, first, last);
  }
  // The speckle itself lies on the pane: its returns and its saturated core.
  {
    const float band = static_cast<float>(params_.circularity.depth_band_m);
    for (int y = speckle.bbox.y; y < speckle.bbox.br().y; ++y) {
      for (int x = speckle.bbox.x; x < speckle.bbox.br().x; ++x) {
        const float d = metric_.at<float>(y, x);
        if (d <= 0.f || std::abs(d - speckle.depth_m) <= band) mark_glass(x, y);
      }
    }
  }
  // The mixed pixels at the pane's edge first: then the returns that bound the fill are its frame's.
  if (!amplitude_.empty() && params_.reprojection.edge_spill_ratio > 0) filled += take_spilled_edge(pane, bounds);
  if (params_.reprojection.enclosed_returns) {
    const cv::Rect taken_box = bounds.rect();
    const double speckle_range =
        detection.depth_m * std::hypot((detection.pixel.x - intrinsics.cx) / intrinsics.fx,
                                       (detection.pixel.y - intrinsics.cy) / intrinsics.fy, 1.0);
    // The halo's disc: the blob's equivalent radius (its area takes in a saturated core) times the factor.
    const double halo_radius =
        params_.reprojection.halo_radius_factor * std::sqrt(speckle.area_px / M_PI);
    filled += take_enclosed_returns(pane, taken_box, speckle_range, detection.pixel, halo_radius, intrinsics, bounds);
  }

  out.filled_pixels = filled;
  out.region = bounds.rect();
}

uint32_t Pipeline::take_spilled_edge(const PaneDepth& pane, PixelBounds& bounds) {
  constexpr int kPasses = 2;     // the core blur's reach, px
  constexpr int kReference = 3;  // the surface's own light is looked for this far, px
  const float band = static_cast<float>(params_.circularity.depth_band_m);
  const float ratio = static_cast<float>(params_.reprojection.edge_spill_ratio);
  const cv::Rect image(0, 0, metric_.cols, metric_.rows);
  uint32_t taken = 0;
  for (int pass = 0; pass < kPasses; ++pass) {
    const cv::Rect box = bounds.rect();
    if (box.empty()) break;
    // One pixel inside the image's border, so each has its four neighbours.
    const cv::Rect scan = cv::Rect(box.x - 1, box.y - 1, box.width + 2, box.height + 2) & cv::Rect(1, 1, image.width - 2, image.height - 2);
    spilled_.clear();
    for (int y = scan.y; y < scan.br().y; ++y) {
      const uint8_t* m = result_.mask.ptr<uint8_t>(y);
      const uint8_t* above = result_.mask.ptr<uint8_t>(y - 1);
      const uint8_t* below = result_.mask.ptr<uint8_t>(y + 1);
      const float* z = metric_.ptr<float>(y);
      const uint16_t* a = amplitude_.ptr<uint16_t>(y);
      for (int x = scan.x; x < scan.br().x; ++x) {
        if (m[x] != 0 || !(z[x] > 0.f) || (m[x - 1] | m[x + 1] | above[x] | below[x]) == 0) continue;
        const float pane_z = pane.at(x, y);
        if (!(pane_z > 0.f) || std::abs(z[x] - pane_z) > band) continue;
        // The brightest return of the same surface nearby, not glass itself.
        const cv::Rect window = cv::Rect(x - kReference, y - kReference, 2 * kReference + 1, 2 * kReference + 1) & image;
        uint16_t brightest = 0;
        for (int v = window.y; v < window.br().y; ++v) {
          const uint8_t* mv = result_.mask.ptr<uint8_t>(v);
          const float* zv = metric_.ptr<float>(v);
          const uint16_t* av = amplitude_.ptr<uint16_t>(v);
          for (int u = window.x; u < window.br().x; ++u) {
            if (mv[u] == 0 && zv[u] > 0.f && std::abs(zv[u] - z[x]) <= band) brightest = std::max(brightest, av[u]);
          }
        }
        if (static_cast<float>(a[x]) < ratio * static_cast<float>(brightest)) spilled_.emplace_back(x, y);
      }
    }
    if (spilled_.empty()) break;
    // Taken after the pass, so a pass reaches one pixel farther out.
    for (const cv::Point& p : spilled_) {
      result_.mask.at<uint8_t>(p) = 255;
      fill_.at<float>(p) = pane.at(p.x, p.y);
      bounds.add(p.x, p.y);
      ++taken;
    }
  }
  return taken;
}

float Pipeline::bounding_amplitude(const PaneDepth& pane, const cv::Rect& box) {
  // Just outside the fill at each end of each row and each column: its frame (not the returns it
  // encloses, which may be stray light themselves).
  const float band = static_cast<float>(params_.circularity.depth_band_m);
  const cv::Rect image(0, 0, metric_.cols, metric_.rows);
  blob_amplitudes_.clear();
  auto take = [&](int x, int y) {
    if (!image.contains(cv::Point(x, y))) return;
    const float z = metric_.at<float>(y, x);
    const float pane_z = pane.at(x, y);
    if (z > 0.f && pane_z > 0.f && std::abs(z - pane_z) <= band) blob_amplitudes_.push_back(amplitude_.at<uint16_t>(y, x));
  };
  for (int y = box.y; y < box.br().y; ++y) {
    int first = 0, last = 0;
    if (!mask_row_span(result_.mask.ptr<uint8_t>(y), box.x, box.br().x, first, last)) continue;
    take(first - 1, y);
    take(last + 1, y);
  }
  for (int i = 0; i < box.width; ++i) {
    const int first = column_first_[static_cast<size_t>(i)], last = column_last_[static_cast<size_t>(i)];
    if (first > last || result_.mask.at<uint8_t>(first, box.x + i) == 0) continue;
    take(box.x + i, first - 1);
    take(box.x + i, last + 1);
  }
  return blob_amplitudes_.empty() ? 0.f : static_cast<float>(median_in_place(blob_amplitudes_));
}

uint32_t Pipeline::take_enclosed_returns(const PaneDepth& pane, const cv::Rect& box, double speckle_range_m,
                                         cv::Point2f speckle, double halo_radius_px,
                                         const CameraIntrinsics& intrinsics, PixelBounds& bounds) {
  if (box.empty()) return 0;
  // Enclosed: glass on both sides along its row and along its column; sparse: a scattered return,
  // not a surface. A frame, a mullion or a transom reaches the region's edge along one axis at
  // least, so it stays out; the halo's scattered returns, and whatever lies on the pane inside it,
  // are taken. Each column's first and last glass row, scanned in from both ends (the region is
  // dense, so the scans stop at once).
  column_first_.resize(static_cast<size_t>(box.width));
  column_last_.resize(static_cast<size_t>(box.width));
  for (int i = 0; i < box.width; ++i) {
    const int x = box.x + i;
    int first = box.y, last = box.br().y - 1;
    while (first <= last && result_.mask.at<uint8_t>(first, x) == 0) ++first;
    while (last > first && result_.mask.at<uint8_t>(last, x) == 0) --last;
    column_first_[static_cast<size_t>(i)] = first;
    column_last_[static_cast<size_t>(i)] = last;
  }
  const float band = static_cast<float>(params_.circularity.depth_band_m);
  const float range = static_cast<float>(speckle_range_m);
  const float halo_radius_sq = static_cast<float>(halo_radius_px * halo_radius_px);
  // Stray light: below this amplitude a return is no surface (0: no amplitude, or the rule off).
  const bool stray_rule = !amplitude_.empty() && params_.reprojection.scatter_amplitude_ratio > 0;
  const float stray_below =
      stray_rule ? static_cast<float>(params_.reprojection.scatter_amplitude_ratio) * bounding_amplitude(pane, box) : 0.f;
  uint32_t taken = 0;
  for (int y = box.y; y < box.br().y; ++y) {
    uint8_t* m = result_.mask.ptr<uint8_t>(y);
    const float* z = metric_.ptr<float>(y);
    float* f = fill_.ptr<float>(y);
    int first = 0, last = 0;
    mask_row_span(m, box.x, box.br().x, first, last);  // none: the loop below runs over nothing
    const float ray_y = static_cast<float>((y - intrinsics.cy) / intrinsics.fy);
    const uint16_t* a = stray_rule ? amplitude_.ptr<uint16_t>(y) : nullptr;
    for (int x = first + 1; x < last; ++x) {
      if (m[x] != 0 || !(z[x] > 0.f)) continue;
      const size_t column = static_cast<size_t>(x - box.x);
      if (y <= column_first_[column] || y >= column_last_[column]) continue;
      const float pane_z = pane.at(x, y);
      if (a != nullptr && pane_z > 0.f && static_cast<float>(a[x]) < stray_below) {
        m[x] = 255;
        f[x] = z[x] < pane_z - band ? z[x] : pane_z;  // never farther than it was measured
        ++taken;
        bounds.add(x, y);
        continue;
      }
      const float ray_x = static_cast<float>((x - intrinsics.cx) / intrinsics.fx);
      const float path = z[x] * std::sqrt(1.f + ray_x * ray_x + ray_y * ray_y);
      // On the pane's plane, or at the speckle's own range: light the lens scattered from it.
      if (!(pane_z > 0.f)) continue;
      const bool at_range = std::abs(path - range) <= band;
      if (std::abs(z[x] - pane_z) > band && !at_range) continue;
      const float dx = static_cast<float>(x) - speckle.x, dy = static_cast<float>(y) - speckle.y;
      const bool in_halo = at_range && dx * dx + dy * dy <= halo_radius_sq;
      if (!in_halo && empty_space_.fill_of(cv::Rect(x - 2, y - 2, 5, 5)) > params_.reprojection.enclosed_max_fill) continue;
      m[x] = 255;
      f[x] = pane_z;
      ++taken;
      bounds.add(x, y);
    }
  }
  return taken;
}

void Pipeline::set_output(cv::Mat fused, cv::Mat mask) {
  // create() and copyTo() keep an image of the right size and type, wherever its memory is.
  result_.fused = fused;
  result_.mask = mask;
}

void Pipeline::write_fused(const cv::Mat& raw) {
  raw.copyTo(result_.fused);
  // Only the filled boxes can differ from the raw depth.
  for (const GlassDetection& d : result_.detections) {
    if (d.region.empty()) continue;
    if (raw.type() == CV_16UC1) write_filled<uint16_t>(result_.mask(d.region), fill_(d.region), result_.fused(d.region));
    else write_filled<float>(result_.mask(d.region), fill_(d.region), result_.fused(d.region));
  }
}

}  // namespace glassfuse
