#pragma once
// Stage 3: speckle candidates from a bright-disk and a dark-ring kernel (paper, K_B and K_R).
#include <cstdint>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

namespace glassfuse {

// How the kernels are sized (docs/pipeline.md, stage 3): `fixed` is the paper's single 21:11:21
// kernel; `sonar` scores the scales of the bank whose speckle radius is within `radius_tolerance`
// of the radius the law predicts at the sonar range (the whole bank without a usable reading);
// `multi` always scores the whole bank and keeps the best pair per location.
enum class ScaleMode { kFixed, kSonar, kMulti };
const char* scale_mode_name(ScaleMode mode);
bool parse_scale_mode(const std::string& name, ScaleMode& mode);

struct SpeckleParams {
  ScaleMode scale_mode = ScaleMode::kSonar;
  // The speckle is the camera's illuminator mirrored by the pane (a source at 2d), widened by
  // saturation and blooming: radius_px(d) = radius_at_1m_px * d^-radius_exponent.
  double radius_at_1m_px = 30.0;
  double radius_exponent = 0.75;
  double radius_tolerance = 1.6;  // sonar mode: scales within [R / tol, R * tol] of the law's R (and the size check)
  double min_radius_px = 8.0;     // the bank covers speckle radii from here ...
  double max_radius_px = 45.0;    // ... to here
  int scales_per_octave = 3;      // bank spacing: radii step by 2^(1 / scales_per_octave)
  double kernel_fill = 0.82;      // speckle radius / r_B a scale is sized for (paper: ~17 px in 21)
  int r_bright = 21;         // r_B
  int r_in = 11;             // r_in of the ring
  int r_out = 21;            // r_out of the ring
  double score_min = 0.3;    // a peak's score must lie in [score_min, score_max]
  double score_max = 0.9;
  int peak_radius = 5;       // a peak is the maximum of its (2 * peak_radius + 1)^2 window
  int max_candidates = 64;   // blobs measured per frame, most isolated pairs first (see Pipeline)
};

struct SpeckleCandidate {
  cv::Point2f pixel;         // the disk peak, image coordinates
  float disk_score = 0;
  float ring_score = 0;
  cv::Point2f ring_pixel;
  int kernel_radius = 0;     // r_B of the kernel that found it, in image pixels
};

// The discrete kernels of the paper, normalised by their sums (for reference and tests).
cv::Mat bright_disk_kernel(int r_bright);
cv::Mat dark_ring_kernel(int r_in, int r_out);

// Computes both response maps exactly (equal to cv::filter2D of the 0/1 image with the normalised
// kernels, zero outside the image) with per-row prefix sums: O(r) per pixel instead of O(r^2).
class SpeckleDetector {
 public:
  static constexpr size_t kMaxPairs = 512;  // bound on the pairs returned per frame

  // `cell_weight`: the value of a fully valid pixel of the image given to detect(): 1 for the 0/1
  // validity map, 4^L for level L of its count pyramid (each cell counts the returns it covers).
  explicit SpeckleDetector(const SpeckleParams& params = {}, int cell_weight = 1);

  // `valid` is CV_8UC1, 1 (cell_weight) where the filtered depth has a return; the responses are
  // fractions of each kernel's support with a return. Responses are computed in `roi`.
  // Returns every disk/ring pair (up to kMaxPairs), strongest disk response first.
  // Only pixels whose responses can lie in [score_min, score_max] are scored: the returns in the
  // square around a pixel bound both kernels' sums, so a pixel with too few (empty space) or too
  // many (a solid wall) returns in it is left out; the pairs are those of the exact maps.
  const std::vector<SpeckleCandidate>& detect(const cv::Mat& valid, const cv::Rect& roi);

  // The last response maps (CV_32FC1, the size of the last ROI). After compute_responses() exact;
  // after detect() exact where a response can reach the score window, elsewhere kBelowWindow (both
  // responses surely below score_min) or kAboveWindow (both surely above score_max).
  const cv::Mat& disk_response() const { return disk_response_; }
  const cv::Mat& ring_response() const { return ring_response_; }
  static constexpr float kBelowWindow = 0.f, kAboveWindow = 1.f;

  // Exact response maps at every pixel of the ROI, for tests and benchmarks.
  void compute_responses(const cv::Mat& valid, const cv::Rect& roi);

 private:
  struct Peak {
    float score;
    int x, y;
  };
  // Responses in the ROI; `prune`: only where the score window can be reached (see detect()).
  void score(const cv::Mat& valid, const cv::Rect& roi, bool prune);
  // Marks decided_ and live_rows_ from the square counts; false if nothing can be decided.
  bool classify(const cv::Mat& valid);
  void find_peaks(const cv::Mat& response, std::vector<Peak>& peaks);
  void window_max(const cv::Mat& in, cv::Mat& out);
  cv::Point2f plateau_centre(const Peak& peak);
  cv::Point2f plateau_centre_by_bits(const Peak& peak);   // a disk at most 64 px wide
  cv::Point2f plateau_centre_by_spans(const Peak& peak);  // any disk

  SpeckleParams params_;
  int cell_weight_ = 1;
  std::vector<int> half_widths_[3];  // per |dy|, for r_bright, r_in, r_out
  int pad_ = 0;
  cv::Rect roi_;
  cv::Mat prefix_;                   // CV_16UC1 row prefix sums of the padded ROI
  std::vector<const uint16_t*> prefix_rows_;  // the prefix rows around one ROI row
  std::vector<uint16_t> row_sums_[3];  // one ROI row's disk sums, per radius as half_widths_
  cv::Mat decided_;                  // CV_8UC1: 0 scored, kBelow / kAbove (see classify)
  std::vector<int32_t> square_sum_;  // classify's running sums of the (2 pad_ + 1)^2 square
  std::vector<uint8_t> live_rows_;   // per ROI row: some pixel scored (all rows if not pruned)
  bool any_live_ = true;
  cv::Mat disk_response_, ring_response_, dilated_, row_max_;
  cv::Mat claimed_;                  // CV_8UC1: within peak_radius of a kept peak
  cv::Mat visited_;                  // CV_32SC1: plateau flood-fill marks, by generation
  int visit_generation_ = 0;
  std::vector<cv::Point> flood_;
  uint64_t plateau_bits_[64] = {}, plateau_seen_[64] = {};  // plateau_centre_by_bits: per disk row
  std::vector<uint8_t> peak_marks_;  // one row of find_peaks
  std::vector<float> padded_row_;     // window_max's horizontal pass
  std::vector<Peak> disk_peaks_, ring_peaks_;
  std::vector<uint64_t> sort_keys_;   // find_peaks' order: score and index in one key
  std::vector<Peak> unsorted_peaks_;
  std::vector<int> ring_by_row_;      // ring peak indices by row, strongest first within a row
  std::vector<int> ring_row_start_;   // ring_by_row_[start[y], start[y + 1]) lie on ROI row y
  std::vector<int> ring_row_fill_;
  std::vector<SpeckleCandidate> candidates_;
  int duplicate_cols_ = 0, duplicate_rows_ = 0;
  std::vector<int> duplicate_head_;   // per cell, the last kept candidate in it (-1: none) ...
  std::vector<int> duplicate_next_;   // ... and per candidate, the one kept before it in its cell
};

}  // namespace glassfuse
