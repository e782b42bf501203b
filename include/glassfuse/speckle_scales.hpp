#pragma once
// Stage 3 at the speckle's size: the paper's 21:11:21 kernels at the radii a speckle can have (it
// shrinks roughly as 1/d), scored on a count pyramid of the validity map so that a 45 px speckle
// costs what a 10 px one does. `fixed` mode is the paper's single kernel, unchanged.
#include <optional>
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/speckle_detector.hpp"

namespace glassfuse {

struct SpeckleScale {
  double speckle_radius_px = 0;   // the speckle radius this scale is sized for, image pixels
  int level = 0;                  // runs on cells of 2^level x 2^level image pixels
  int r_bright = 0, r_in = 0, r_out = 0;  // kernel radii in cells of its level
  int image_radius() const { return r_bright << level; }
};

// The radius the law predicts for a pane at `range_m` (> 0), image pixels.
double expected_speckle_radius_px(const SpeckleParams& params, double range_m);
// The ratio between neighbouring scales of the bank: 2^(1 / scales_per_octave).
double speckle_bank_step(const SpeckleParams& params);

// The scales scale_mode uses: one level-0 scale with the paper's radii for `fixed`, else the bank
// from min_radius_px to max_radius_px, smallest first. Assumes `params` passed validate().
std::vector<SpeckleScale> speckle_scales(const SpeckleParams& params);

class ScaledSpeckleDetector {
 public:
  explicit ScaledSpeckleDetector(const SpeckleParams& params = {});

  // `valid`: CV_8UC1, 1 where the filtered depth has a return. `range_m`: a usable sonar range,
  // which sonar mode sizes the kernels by. Returns at most SpeckleDetector::kMaxPairs pairs, the best
  // pair per location (the one whose scores sit deepest inside the score window), image pixels.
  const std::vector<SpeckleCandidate>& detect(const cv::Mat& valid, const cv::Rect& roi,
                                              std::optional<double> range_m);

  const std::vector<SpeckleScale>& scales() const { return scales_; }
  const std::vector<int>& active_scales() const { return active_; }  // scored in the last frame
  const SpeckleDetector& detector(size_t scale) const { return detectors_[scale]; }
  const cv::Mat& level_image(int level) const { return levels_[static_cast<size_t>(level)]; }

 private:
  void choose_scales(std::optional<double> range_m);
  void build_levels(const cv::Mat& valid, int top_level);

  SpeckleParams params_;
  std::vector<SpeckleScale> scales_;
  std::vector<SpeckleDetector> detectors_;
  std::vector<cv::Mat> levels_;   // levels_[L]: returns per 2^L x 2^L cell (level 0 is `valid`)
  std::vector<int> active_;
  std::vector<SpeckleCandidate> pooled_, candidates_;
  std::vector<std::pair<float, size_t>> order_;
};

}  // namespace glassfuse
