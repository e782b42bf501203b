#include "glassfuse/speckle_scales.hpp"

#include <algorithm>
#include <cmath>

namespace glassfuse {

namespace {

constexpr int kMaxLevel = 3;  // cells of 8x8 px: a 45 px speckle runs there
// Each scale runs on the coarsest level where its disk is still at least this many cells across
// (radius): 6-12 cells per level keeps the disk round (a 6-cell digital disk is within 3 % of
// pi r^2) and the ring (3-6 cells inside) distinct, while a 12-40 px speckle costs 1/4-1/64 of what
// its kernel would cost at full resolution.
constexpr double kSmallestKernelCells = 6.0;

// How deep inside [lo, hi] both scores sit: the pair whose kernel fits the speckle best has the
// largest margin (a kernel too small saturates the disk, one too large empties it).
float window_margin(const SpeckleCandidate& c, double lo, double hi) {
  const double m = std::min({c.disk_score - lo, hi - c.disk_score, c.ring_score - lo, hi - c.ring_score});
  return static_cast<float>(m);
}

}  // namespace

const char* scale_mode_name(ScaleMode mode) {
  switch (mode) {
    case ScaleMode::kFixed: return "fixed";
    case ScaleMode::kSonar: return "sonar";
    case ScaleMode::kMulti: return "multi";
  }
  return "unknown";
}

bool parse_scale_mode(const std::string& name, ScaleMode& mode) {
  for (ScaleMode m : {ScaleMode::kFixed, ScaleMode::kSonar, ScaleMode::kMulti}) {
    if (name == scale_mode_name(m)) {
      mode = m;
      return true;
    }
  }
  return false;
}

double expected_speckle_radius_px(const SpeckleParams& params, double range_m) {
  return params.radius_at_1m_px * std::pow(range_m, -params.radius_exponent);
}

double speckle_bank_step(const SpeckleParams& params) { return std::pow(2.0, 1.0 / params.scales_per_octave); }

std::vector<SpeckleScale> speckle_scales(const SpeckleParams& params) {
  if (params.scale_mode == ScaleMode::kFixed) {
    SpeckleScale paper;
    paper.speckle_radius_px = params.kernel_fill * params.r_bright;
    paper.r_bright = params.r_bright;
    paper.r_in = params.r_in;
    paper.r_out = params.r_out;
    return {paper};
  }
  // Geometric radii min_radius * step^k while the scale's lower half step still reaches max_radius.
  const double step = speckle_bank_step(params);
  const double in_ratio = static_cast<double>(params.r_in) / params.r_bright;
  const double out_ratio = static_cast<double>(params.r_out) / params.r_bright;
  std::vector<SpeckleScale> bank;
  for (int k = 0;; ++k) {
    const double radius = params.min_radius_px * std::pow(step, k);
    if (radius / std::sqrt(step) > params.max_radius_px || k > 8 * params.scales_per_octave) break;
    SpeckleScale s;
    s.speckle_radius_px = radius;
    const double full_radius = radius / params.kernel_fill;
    s.level = std::clamp(static_cast<int>(std::floor(std::log2(full_radius / kSmallestKernelCells) + 1e-9)), 0, kMaxLevel);
    const double r_bright = full_radius / static_cast<double>(1 << s.level);
    s.r_bright = std::max(2, static_cast<int>(std::lround(r_bright)));
    s.r_out = std::max(2, static_cast<int>(std::lround(r_bright * out_ratio)));
    s.r_in = std::clamp(static_cast<int>(std::lround(r_bright * in_ratio)), 1, s.r_out - 1);
    bank.push_back(s);
  }
  return bank;
}

ScaledSpeckleDetector::ScaledSpeckleDetector(const SpeckleParams& params)
    : params_(params), scales_(speckle_scales(params)) {
  for (const SpeckleScale& s : scales_) {
    SpeckleParams kernel = params;
    kernel.r_bright = s.r_bright;
    kernel.r_in = s.r_in;
    kernel.r_out = s.r_out;
    // The peak window keeps the paper's proportion to the kernel (5 px for r_B = 21).
    if (params.scale_mode != ScaleMode::kFixed) {
      kernel.peak_radius = std::max(1, static_cast<int>(std::lround(params.peak_radius * s.r_bright / 21.0)));
    }
    detectors_.emplace_back(kernel, 1 << (2 * s.level));
  }
  levels_.resize(kMaxLevel + 1);
  active_.reserve(scales_.size());
  pooled_.reserve(SpeckleDetector::kMaxPairs * scales_.size());
  candidates_.reserve(SpeckleDetector::kMaxPairs);
  order_.reserve(SpeckleDetector::kMaxPairs * scales_.size());
}

void ScaledSpeckleDetector::choose_scales(std::optional<double> range_m) {
  active_.clear();
  const int n = static_cast<int>(scales_.size());
  if (params_.scale_mode != ScaleMode::kSonar || !range_m || !(*range_m > 0)) {
    for (int i = 0; i < n; ++i) active_.push_back(i);
    return;
  }
  const double expected = expected_speckle_radius_px(params_, *range_m);
  const double lo = expected / params_.radius_tolerance, hi = expected * params_.radius_tolerance;
  int nearest = 0;
  for (int i = 0; i < n; ++i) {
    const double r = scales_[static_cast<size_t>(i)].speckle_radius_px;
    if (r >= lo && r <= hi) active_.push_back(i);
    if (std::abs(std::log(r / expected)) < std::abs(std::log(scales_[static_cast<size_t>(nearest)].speckle_radius_px / expected))) {
      nearest = i;
    }
  }
  if (active_.empty()) active_.push_back(nearest);  // the law predicts a size outside the bank
}

void ScaledSpeckleDetector::build_levels(const cv::Mat& valid, int top_level) {
  levels_[0] = valid;
  for (int level = 1; level <= top_level; ++level) {
    const cv::Mat& below = levels_[static_cast<size_t>(level - 1)];
    cv::Mat& cells = levels_[static_cast<size_t>(level)];
    cells.create(below.rows / 2, below.cols / 2, CV_8UC1);
    const int cols = cells.cols;  // a local: a byte store could alias the Mat's own field
    for (int y = 0; y < cells.rows; ++y) {
      const uint8_t* __restrict a = below.ptr<uint8_t>(2 * y);
      const uint8_t* __restrict b = below.ptr<uint8_t>(2 * y + 1);
      uint8_t* __restrict out = cells.ptr<uint8_t>(y);
      for (int x = 0; x < cols; ++x) {
        out[x] = static_cast<uint8_t>(a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1]);
      }
    }
  }
}

const std::vector<SpeckleCandidate>& ScaledSpeckleDetector::detect(const cv::Mat& valid, const cv::Rect& roi,
                                                                   std::optional<double> range_m) {
  CV_Assert(valid.type() == CV_8UC1);
  choose_scales(range_m);
  int top = 0;
  for (int i : active_) top = std::max(top, scales_[static_cast<size_t>(i)].level);
  build_levels(valid, top);

  pooled_.clear();
  for (int i : active_) {
    const SpeckleScale& s = scales_[static_cast<size_t>(i)];
    const int cell = 1 << s.level;
    const cv::Rect level_roi(roi.x / cell, roi.y / cell, (roi.width + cell - 1) / cell, (roi.height + cell - 1) / cell);
    const auto& found = detectors_[static_cast<size_t>(i)].detect(levels_[static_cast<size_t>(s.level)], level_roi);
    // A cell's centre in image pixels: (c + 0.5) * cell - 0.5.
    const float scale = static_cast<float>(cell), offset = 0.5f * static_cast<float>(cell) - 0.5f;
    for (SpeckleCandidate c : found) {
      c.pixel = c.pixel * scale + cv::Point2f(offset, offset);
      c.ring_pixel = c.ring_pixel * scale + cv::Point2f(offset, offset);
      c.kernel_radius = s.image_radius();
      pooled_.push_back(c);
    }
  }
  if (active_.size() == 1) {  // one scale: its pairs as they are (the paper's order)
    candidates_.assign(pooled_.begin(), pooled_.end());
    return candidates_;
  }
  // Best pair per location: the largest kernel whose scores are in the window is the one that
  // holds the whole blob; among equal kernels, the pair deepest inside the window. A pair within
  // its own kernel radius of a kept pair is the same spot seen by a smaller scale. Measured from the
  // smaller kernel, not the larger: a large kernel also fires on a pattern of bars (manifestation
  // bands, mullions) and would otherwise hide a true speckle beside it. The copies a small kernel
  // finds on a cored speckle's rim are one blob, merged when the pipeline measures them.
  order_.clear();
  for (size_t i = 0; i < pooled_.size(); ++i) {
    const float size_rank = -1000.f * static_cast<float>(pooled_[i].kernel_radius);
    order_.push_back({size_rank - window_margin(pooled_[i], params_.score_min, params_.score_max), i});
  }
  std::sort(order_.begin(), order_.end());
  candidates_.clear();
  for (const auto& entry : order_) {
    if (candidates_.size() >= SpeckleDetector::kMaxPairs) break;
    const SpeckleCandidate& c = pooled_[entry.second];
    bool taken = false;
    for (const SpeckleCandidate& kept : candidates_) {
      const float reach = static_cast<float>(c.kernel_radius);  // sorted largest first: c's is the smaller
      const cv::Point2f d = c.pixel - kept.pixel;
      if (d.x * d.x + d.y * d.y < reach * reach) {
        taken = true;
        break;
      }
    }
    if (!taken) candidates_.push_back(c);
  }
  return candidates_;
}

}  // namespace glassfuse
