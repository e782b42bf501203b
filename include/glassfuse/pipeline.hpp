#pragma once
// The paper's pipeline, stage by stage, over one depth frame and an optional sonar reading.
// Owns every buffer it uses: in steady state a frame costs no heap allocation on our side.
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/cored_speckle.hpp"
#include "glassfuse/depth_image.hpp"
#include "glassfuse/pipeline_parameters.hpp"
#include "glassfuse/pixel_bounds.hpp"
#include "glassfuse/reprojection.hpp"
#include "glassfuse/speckle_scales.hpp"

namespace glassfuse {

// Where a detection's filled pixels came from: this frame's speckle, or a pane remembered in the map
// (src/map/) and drawn into a frame that shows no speckle of it.
enum class DetectionSource : uint8_t { kSpeckle = 0, kMap = 1 };
const char* detection_source_name(DetectionSource source);

struct GlassDetection {
  DetectionSource source = DetectionSource::kSpeckle;
  cv::Point2f pixel;       // speckle centroid (kMap: the centre of the filled box)
  float depth_m = 0;       // speckle depth along the optical axis
  PanePlane plane;
  uint32_t track_id = 0;
  uint32_t hits = 0;
  cv::Rect region;         // bounding box of the filled pixels
  uint32_t filled_pixels = 0;
  float circularity = 0;
  float empty_ratio = 0;
};

// What became of each candidate; tests and tools read this to see why one was dropped.
enum class CandidateOutcome { kNoBlob, kNotIsland, kWrongSize, kNotCircular, kNotSpecular, kOblique, kNotEmpty, kTentative, kConfirmed, kNoRegion };
const char* candidate_outcome_name(CandidateOutcome outcome);

struct CandidateRecord {
  cv::Point2f pixel;
  bool from_core = false;  // a saturated core's centroid (SpeckleCores), not a disk/ring pair
  float disk_score = 0, ring_score = 0;
  int kernel_radius = 0;   // r_B of the scale that found it, image pixels
  SpeckleBlob blob;
  CoredDisk disk;          // a cored blob's disk about its core (found only for cored blobs)
  BlobIncidence incidence;
  float empty_ratio = 1;
  CandidateOutcome outcome = CandidateOutcome::kNoBlob;
};

struct StageTimings {
  double convert_us = 0, sonar_us = 0, speckle_us = 0, verify_us = 0, regions_us = 0, fill_us = 0, total_us = 0;
};

struct PipelineResult {
  cv::Mat fused;           // the input's encoding: raw depth with glass filled in
  cv::Mat mask;            // CV_8UC1, 255 = glass
  std::vector<GlassDetection> detections;
  std::vector<CandidateRecord> candidates;
  SonarStatus sonar = SonarStatus::kMissing;
  double sonar_range_m = 0;   // when sonar == kUsed
  double sonar_age_s = 0;     // when sonar == kUsed: the frame's stamp minus the reading's (< 0: a later reading)
  double sonar_cutoff_m = 0;
  double expected_radius_px = 0;  // the radius law at the sonar range (0: no usable reading)
  AmplitudeStatus amplitude = AmplitudeStatus::kAbsent;  // whether the frame's amplitude image was read
  int core_pixels = 0;            // saturated core pixels put back for the detector (SpeckleCores)
  int scales_scored = 0;          // kernel scales scored this frame
  int filtered_pixels = 0;    // removed by the sonar filter
  bool valid_pixels = false;  // false: the frame had no return at all
  bool tracker_reset = false; // the stamp went backwards: tracks were cleared
  StageTimings timings;
};

class Pipeline {
 public:
  // Throws ParameterError if `params` is not a valid set.
  explicit Pipeline(const PipelineParameters& params = {});

  // Throws InputError for a frame it cannot read (empty, wrong type, bad intrinsics). The result
  // stays valid until the next call.
  const PipelineResult& process(const DepthFrameView& frame, const std::optional<SonarReading>& sonar);

  // Takes effect from the next frame; tracks survive. Throws ParameterError, keeping the old set.
  void set_parameters(const PipelineParameters& params);
  const PipelineParameters& parameters() const { return params_; }
  void reset();  // forget tracks and the previous stamp
  // Measure every candidate's blob in full, also one refused as not an island before its outline
  // was traced (CircularityCheck::set_measure_refused_blobs): for a listing of the candidates'
  // radius and roundness. The outcomes, masks and depth are the same either way; only slower.
  void set_measure_refused_blobs(bool on) { circularity_.set_measure_refused_blobs(on); }
  // The last frame's depth in metres after the sonar filter (CV_32FC1, 0 = no return): what later
  // stages (the pane map) judge returns by. Valid until the next call.
  const cv::Mat& filtered_metres() const { return metric_; }
  // The same before the sonar filter, on a frame with a speckle detection (where the pane map may
  // take a detection back and restore what it filled); elsewhere filtered_metres().
  const cv::Mat& unfiltered_metres() const { return unfiltered_current_ ? unfiltered_ : metric_; }
  // The last frame's result, writable: for a later stage that adds to it in place (the pane map,
  // MapStage::apply_in_place) instead of copying it. The next call overwrites it as always.
  PipelineResult& last_result() { return result_; }
  // Where the next frame's fused depth and mask are written: images over the caller's memory (the
  // node: the outgoing message's buffers, so it copies neither), taken when they have the frame's
  // size and type (fused: the input's, mask: CV_8UC1), else the pipeline uses buffers of its own.
  // The memory must stay valid while the result is read; set it again before each frame whose
  // memory may have moved.
  void set_output(cv::Mat fused, cv::Mat mask);

 private:
  void check_input(const DepthFrameView& frame) const;
  void convert_to_metres(const cv::Mat& depth);
  double speckle_offset_x(const CameraIntrinsics& intrinsics) const;
  // `speckle`: the confirmed candidate's blob (detection.pixel is its centroid).
  void fill_region(const GlassDetection& detection, const SpeckleBlob& speckle, int region,
                   const CameraIntrinsics& intrinsics, GlassDetection& out);
  // Returns that the filled region encloses and that lie on the pane, or carry the speckle's own
  // path length (its halo): the pane is there too. Returns how many pixels it took.
  // Within `halo_radius_px` of the speckle, those at its range are taken however dense.
  // ReprojectionParams::edge_spill_ratio: the mixed pixels at the fill's edge (amplitude only).
  uint32_t take_spilled_edge(const PaneDepth& pane, PixelBounds& bounds);
  // The median amplitude of the returns on the pane's plane next to the fill: its frame's light.
  float bounding_amplitude(const PaneDepth& pane, const cv::Rect& box);
  uint32_t take_enclosed_returns(const PaneDepth& pane, const cv::Rect& box, double speckle_range_m,
                                 cv::Point2f speckle, double halo_radius_px, const CameraIntrinsics& intrinsics,
                                 PixelBounds& bounds);
  void write_fused(const cv::Mat& raw);
  // Stage 4 for a disk/ring pair, and for a saturated core (the disk about it); both then judge_shape.
  int patch_radius(int kernel_radius) const;
  void measure_blob(CandidateRecord& record, const cv::Mat& core);
  void judge(CandidateRecord& record, const CameraIntrinsics& intrinsics);
  void judge_cored(CandidateRecord& record, const CameraIntrinsics& intrinsics);
  // Circularity, specularity, then surroundings (empty space around `surrounded`).
  void judge_shape(CandidateRecord& record, const CameraIntrinsics& intrinsics, const cv::Rect& surrounded);
  // With an amplitude image: the blob is a specular return (see CoreParams::specular_contrast).
  bool looks_specular(const SpeckleBlob& blob);
  // Incidence, then empty space around `surrounded` (the blob's box, or a cored disk's fringe).
  void judge_surroundings(CandidateRecord& record, const CameraIntrinsics& intrinsics, const cv::Rect& surrounded);

  PipelineParameters params_;
  ScaledSpeckleDetector detector_;
  SpeckleCores cores_;
  CoredDiskMeasure cored_disk_;
  CircularityCheck circularity_;
  EmptySpaceCheck empty_space_;
  SpeckleTracker tracker_;
  EmptyRegionSegmenter regions_;

  cv::Mat metric_;     // CV_32FC1 metres, 0 = none, sonar-filtered
  cv::Mat valid_;      // CV_8UC1 0/1 of metric_
  cv::Mat detection_valid_;  // valid_ with the saturated cores set (what the kernels read)
  cv::Mat core_;       // CV_8UC1 1 at core pixels (SpeckleCores)
  cv::Mat amplitude_;  // this frame's amplitude image when it is used, else empty (a header, not a copy)
  std::vector<uint16_t> blob_amplitudes_;  // amplitudes for a median: a blob's returns, a fill's frame
  cv::Mat unfiltered_; // CV_32FC1 metres before the sonar filter, on frames with a confirmed speckle
  bool unfiltered_current_ = false;  // unfiltered_ is this frame's
  cv::Mat occupied_;   // CV_8UC1 1 where a pixel bounds the pane (plane_cut.hpp)
  cv::Mat fill_;       // CV_32FC1 fill depth where mask_ is set
  std::vector<float> span_depth_;  // the pane's depth along one run of a region
  std::vector<int> column_first_, column_last_;  // a filled box's rows of glass, per column
  std::vector<cv::Point> spilled_;                 // take_spilled_edge's pixels of one pass
  std::vector<TrackObservation> observations_;
  std::vector<int> observation_candidate_;
  std::vector<std::pair<double, size_t>> ranked_;  // (isolation, pair index)
  std::optional<int64_t> last_stamp_ns_;
  std::optional<double> last_speckle_x_;  // normalised x of the last confirmed speckle
  int64_t last_speckle_stamp_ns_ = 0;
  PipelineResult result_;
};

}  // namespace glassfuse
