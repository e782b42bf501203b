#include "glassfuse/speckle_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "glassfuse/mat_buffer.hpp"
#include "glassfuse/run_labels.hpp"
#include "glassfuse/simd_clones.hpp"

namespace glassfuse {

namespace {

// Largest |dx| with dx^2 + dy^2 <= r^2, per |dy| in 0..r, in integers (no rounding surprises).
std::vector<int> disk_half_widths(int r) {
  std::vector<int> widths(static_cast<size_t>(r) + 1);
  for (int dy = 0; dy <= r; ++dy) {
    int w = 0;
    while ((w + 1) * (w + 1) + dy * dy <= r * r) ++w;
    widths[static_cast<size_t>(dy)] = w;
  }
  return widths;
}

int disk_taps(const std::vector<int>& widths) {
  int taps = 2 * widths[0] + 1;
  for (size_t dy = 1; dy < widths.size(); ++dy) taps += 2 * (2 * widths[dy] + 1);
  return taps;
}

// Public callers (tests, benchmarks) reach compute_responses from other files, so the clones sit on
// this file-local row function: clang exports no plain symbol for a multiversioned function.
GLASSFUSE_SIMD_CLONES void response_row(const uint16_t* __restrict disk_sum, const uint16_t* __restrict inner_sum,
                                        const uint16_t* __restrict outer_sum, int cols, float disk_norm,
                                        float ring_norm, float* __restrict disk, float* __restrict ring) {
  for (int x = 0; x < cols; ++x) {
    disk[x] = static_cast<float>(disk_sum[x]) * disk_norm;
    ring[x] = static_cast<float>(static_cast<int>(outer_sum[x]) - static_cast<int>(inner_sum[x])) * ring_norm;
  }
}

// dst[i] = src[0] + .. + src[i] (mod 2^16); returns the total. A running sum is one add per pixel
// in a chain; four quarters summed side by side, then offset by the quarters before them, take a
// quarter of the chain's latency. Integer sums mod 2^16: the same values as one chain.
uint16_t row_prefix(const uint8_t* __restrict src, int n, uint16_t* __restrict dst) {
  const int q = n / 4;
  uint16_t run0 = 0, run1 = 0, run2 = 0, run3 = 0;
  for (int i = 0; i < q; ++i) {
    run0 = static_cast<uint16_t>(run0 + src[i]);
    run1 = static_cast<uint16_t>(run1 + src[q + i]);
    run2 = static_cast<uint16_t>(run2 + src[2 * q + i]);
    run3 = static_cast<uint16_t>(run3 + src[3 * q + i]);
    dst[i] = run0;
    dst[q + i] = run1;
    dst[2 * q + i] = run2;
    dst[3 * q + i] = run3;
  }
  for (int i = 4 * q; i < n; ++i) {  // the last quarter's remainder
    run3 = static_cast<uint16_t>(run3 + src[i]);
    dst[i] = run3;
  }
  uint16_t offset = run0;
  for (int i = q; i < 2 * q; ++i) dst[i] = static_cast<uint16_t>(dst[i] + offset);
  offset = static_cast<uint16_t>(offset + run1);
  for (int i = 2 * q; i < 3 * q; ++i) dst[i] = static_cast<uint16_t>(dst[i] + offset);
  offset = static_cast<uint16_t>(offset + run2);
  for (int i = 3 * q; i < n; ++i) dst[i] = static_cast<uint16_t>(dst[i] + offset);
  return static_cast<uint16_t>(offset + run3);
}

// Adds the disk sums of output pixels [x0, x1) of one ROI row to out[0 .. x1 - x0): `rows` points
// at the prefix rows of the disk's dy = -r .. r, `widths` holds its half widths per |dy|.
// prefix row p: p[i] = sum of the first i padded pixels, so a span [a, b] is p[b+1] - p[a].
// 16-bit lanes: a padded row of the 0/1 map is at most 4096 + 128 px, a disk at most pi * 64^2
// px; a pyramid level's row sums cell weights over as many image pixels, so the same bound holds.
// Sixteen pixels at a time summed over all the disk's rows in one vector register (no store and
// reload of the sums per row); the rest pixel by pixel. Integer sums mod 2^16: any order, same sums.
GLASSFUSE_SIMD_CLONES void add_disk_sums(const uint16_t* const* rows, const int* widths, int r, int pad, int x0,
                                         int x1, uint16_t* __restrict out) {
  // GCC and clang vector types (two SSE2 registers in the default build): the compiler does not
  // vectorise the plain loop over a 16-element block by itself.
  typedef uint16_t Block __attribute__((vector_size(32)));
  constexpr int kBlock = static_cast<int>(sizeof(Block) / sizeof(uint16_t));
  int x = x0;
  // Four blocks side by side: the disk row's pointer and width are loaded once per 64 pixels.
  for (; x + 4 * kBlock <= x1; x += 4 * kBlock) {
    Block sum[4], right, left;
    std::memcpy(&sum, out + (x - x0), sizeof sum);
    for (int dy = -r; dy <= r; ++dy) {
      const int w = widths[std::abs(dy)];
      const uint16_t* p = rows[dy + r] + pad + x;
      for (int b = 0; b < 4; ++b) {
        std::memcpy(&right, p + w + 1 + b * kBlock, sizeof right);
        std::memcpy(&left, p - w + b * kBlock, sizeof left);
        sum[b] += right - left;
      }
    }
    std::memcpy(out + (x - x0), &sum, sizeof sum);
  }
  for (; x + kBlock <= x1; x += kBlock) {
    Block sum, right, left;
    std::memcpy(&sum, out + (x - x0), sizeof sum);
    for (int dy = -r; dy <= r; ++dy) {
      const int w = widths[std::abs(dy)];
      std::memcpy(&right, rows[dy + r] + pad + w + 1 + x, sizeof right);
      std::memcpy(&left, rows[dy + r] + pad - w + x, sizeof left);
      sum += right - left;
    }
    std::memcpy(out + (x - x0), &sum, sizeof sum);
  }
  for (; x < x1; ++x) {
    uint16_t sum = 0;
    for (int dy = -r; dy <= r; ++dy) {
      const int w = widths[std::abs(dy)];
      sum = static_cast<uint16_t>(sum + rows[dy + r][pad + w + 1 + x] - rows[dy + r][pad - w + x]);
    }
    out[x - x0] = static_cast<uint16_t>(out[x - x0] + sum);
  }
}

// One ROI row's square counts: acc[x] += (or -=) the returns of padded columns [x, x + side) of one
// prefix row. The spans are exact in 16 bits (a row span is at most cell_weight * side).
GLASSFUSE_SIMD_CLONES void add_square_row(const uint16_t* __restrict p, int side, int cols, int sign,
                                          int32_t* __restrict acc) {
  for (int x = 0; x < cols; ++x) acc[x] += sign * static_cast<int32_t>(static_cast<uint16_t>(p[x + side] - p[x]));
}

// 1 (below) where the square holds at most `below_max`, 2 (above) where at least `above_min`.
GLASSFUSE_SIMD_CLONES void classify_row(const int32_t* __restrict square, int cols, int32_t below_max, int32_t above_min,
                                        uint8_t* __restrict decided) {
  for (int x = 0; x < cols; ++x) {
    decided[x] = static_cast<uint8_t>((square[x] <= below_max) | ((square[x] >= above_min) << 1));
  }
}

// The decided pixels' responses: kBelowWindow or kAboveWindow (the scored spans are written after).
GLASSFUSE_SIMD_CLONES void decided_row(const uint8_t* __restrict decided, int cols, float* __restrict disk,
                                       float* __restrict ring) {
  for (int x = 0; x < cols; ++x) {
    const float v = decided[x] == 2 ? SpeckleDetector::kAboveWindow : SpeckleDetector::kBelowWindow;
    disk[x] = v;
    ring[x] = v;
  }
}

constexpr int kDuplicateCell = 4;  // px, > the 2 px within which a centre is a duplicate
constexpr int kJoinGap = 48;       // px: scored spans closer than this are scored as one
constexpr int kLanes = 16;         // 16-bit lanes of an AVX2 vector (add_disk_sums' block)

int duplicate_cell(float roi_coordinate, int cells) {
  return std::clamp(static_cast<int>(std::floor(roi_coordinate / static_cast<float>(kDuplicateCell))), 0, cells - 1);
}

cv::Mat disk_indicator(int r, int r_exclude) {
  cv::Mat kernel(2 * r + 1, 2 * r + 1, CV_32FC1, cv::Scalar(0));
  for (int y = -r; y <= r; ++y) {
    for (int x = -r; x <= r; ++x) {
      const int d2 = x * x + y * y;
      if (d2 <= r * r && (r_exclude < 0 || d2 > r_exclude * r_exclude)) kernel.at<float>(y + r, x + r) = 1.f;
    }
  }
  return kernel / cv::sum(kernel)[0];
}

}  // namespace

cv::Mat bright_disk_kernel(int r_bright) { return disk_indicator(r_bright, -1); }
cv::Mat dark_ring_kernel(int r_in, int r_out) { return disk_indicator(r_out, r_in); }

SpeckleDetector::SpeckleDetector(const SpeckleParams& params, int cell_weight)
    : params_(params), cell_weight_(cell_weight) {
  CV_Assert(cell_weight >= 1 && cell_weight <= 64);
  half_widths_[0] = disk_half_widths(params.r_bright);
  half_widths_[1] = disk_half_widths(params.r_in);
  half_widths_[2] = disk_half_widths(params.r_out);
  pad_ = std::max(params.r_bright, params.r_out);
  disk_peaks_.reserve(4096);
  ring_peaks_.reserve(4096);
  ring_by_row_.reserve(4096);
  sort_keys_.reserve(4096);
  unsorted_peaks_.reserve(4096);
  candidates_.reserve(kMaxPairs);
  duplicate_next_.reserve(kMaxPairs);
}

void SpeckleDetector::compute_responses(const cv::Mat& valid, const cv::Rect& roi) { score(valid, roi, false); }

bool SpeckleDetector::classify(const cv::Mat& valid) {
  // A kernel's sum lies in [W taps - empty, min(W taps, count)], where count and empty = W area -
  // count are the returns and the missing returns (cell weight W each) of the (2 pad + 1)^2 square
  // around the pixel, which holds both kernels' supports. Each threshold keeps a margin of 1e-4
  // (the float responses round at ~1e-7), so a decided pixel's exact response is also outside the
  // window and below any plateau level (score - 1e-6): its stand-in value changes no peak, window
  // maximum or plateau.
  const int side = 2 * pad_ + 1;
  const double weight = cell_weight_;
  const double taps[2] = {weight * disk_taps(half_widths_[0]),
                          weight * (disk_taps(half_widths_[2]) - disk_taps(half_widths_[1]))};
  constexpr double kMargin = 1e-4;
  int64_t below_max = std::numeric_limits<int32_t>::max(), empty_max = std::numeric_limits<int32_t>::max();
  for (const double t : taps) {
    below_max = std::min(below_max, static_cast<int64_t>(std::ceil((params_.score_min - kMargin) * t)) - 1);
    empty_max = std::min(empty_max, static_cast<int64_t>(std::ceil((1.0 - params_.score_max - kMargin) * t)) - 1);
  }
  const int64_t area = static_cast<int64_t>(cell_weight_) * side * side;
  // A cell above its weight would break the empty count: then nothing is decided (exact scoring).
  uint8_t highest = 0;
  const int x_first = std::max(0, roi_.x - pad_), x_end = std::min(valid.cols, roi_.x + roi_.width + pad_);
  for (int y = std::max(0, roi_.y - pad_); x_end > x_first && y < std::min(valid.rows, roi_.y + roi_.height + pad_); ++y) {
    const uint8_t* __restrict v = valid.ptr<uint8_t>(y);
    for (int x = x_first; x < x_end; ++x) highest = std::max(highest, v[x]);
  }
  if ((below_max < 0 && empty_max < 0) || highest > cell_weight_ || below_max >= area - empty_max) return false;
  const int cols = roi_.width;
  decided_.create(roi_.height, cols, CV_8UC1);
  square_sum_.assign(static_cast<size_t>(cols), 0);
  int32_t* acc = square_sum_.data();
  for (int py = 0; py < side - 1; ++py) add_square_row(prefix_.ptr<uint16_t>(py), side, cols, 1, acc);
  for (int oy = 0; oy < roi_.height; ++oy) {
    add_square_row(prefix_.ptr<uint16_t>(oy + side - 1), side, cols, 1, acc);
    uint8_t* decided = decided_.ptr<uint8_t>(oy);
    classify_row(acc, cols, static_cast<int32_t>(below_max), static_cast<int32_t>(area - empty_max), decided);
    live_rows_[static_cast<size_t>(oy)] = next_of_kind(decided, 0, cols, false) < cols;
    add_square_row(prefix_.ptr<uint16_t>(oy), side, cols, -1, acc);
  }
  return true;
}

void SpeckleDetector::score(const cv::Mat& valid, const cv::Rect& roi, bool prune) {
  CV_Assert(valid.type() == CV_8UC1);
  roi_ = roi & cv::Rect(0, 0, valid.cols, valid.rows);
  // Row prefix sums over the ROI padded by the kernel radius; zero outside the image.
  const int rows = roi_.height + 2 * pad_, cols = roi_.width + 2 * pad_;
  prefix_.create(rows, cols + 1, CV_16UC1);
  // Padded column px is image column x_first + px; [inside_begin, inside_end) lie in the image.
  const int x_first = roi_.x - pad_;
  const int inside_begin = std::clamp(-x_first, 0, cols), inside_end = std::clamp(valid.cols - x_first, inside_begin, cols);
  for (int py = 0; py < rows; ++py) {
    uint16_t* __restrict p = prefix_.ptr<uint16_t>(py);
    const int y = roi_.y - pad_ + py;
    if (y < 0 || y >= valid.rows || valid.cols == 0) {  // a scale with rows but no column: no row to point at
      std::fill(p, p + cols + 1, uint16_t{0});
      continue;
    }
    const uint8_t* __restrict v = valid.ptr<uint8_t>(y);
    std::fill(p, p + inside_begin + 1, uint16_t{0});
    // The index first, and no pointer arithmetic for an empty span: v + x_first alone points before
    // the row, and a scale with rows but no column has null row pointers (undefined either way).
    const int inside = inside_end - inside_begin;
    const uint16_t running = inside > 0 ? row_prefix(v + (x_first + inside_begin), inside, p + inside_begin + 1) : uint16_t{0};
    std::fill(p + inside_end + 1, p + cols + 1, running);
  }

  live_rows_.assign(static_cast<size_t>(roi_.height), 1);
  const bool pruned = prune && classify(valid);
  any_live_ = !pruned || std::find(live_rows_.begin(), live_rows_.end(), 1) != live_rows_.end();
  const float weight = static_cast<float>(cell_weight_);
  const float disk_norm = 1.f / (weight * static_cast<float>(disk_taps(half_widths_[0])));
  const float ring_norm = 1.f / (weight * static_cast<float>(disk_taps(half_widths_[2]) - disk_taps(half_widths_[1])));
  disk_response_.create(roi_.height, roi_.width, CV_32FC1);
  ring_response_.create(roi_.height, roi_.width, CV_32FC1);
  if (visited_.size() != disk_response_.size()) {
    visited_.create(disk_response_.size(), CV_32SC1);
    set_zero(visited_);
    visit_generation_ = 0;
  }
  // r_out == r_bright (the bank's kernels): the outer disk is the bright one, summed once.
  const int outer = params_.r_out != params_.r_bright ? 2 : 0;
  prefix_rows_.resize(static_cast<size_t>(2 * pad_ + 1));
  for (auto& sums : row_sums_) sums.resize(static_cast<size_t>(roi_.width));
  for (int oy = 0; oy < roi_.height; ++oy) {
    float* disk = disk_response_.ptr<float>(oy);
    float* ring = ring_response_.ptr<float>(oy);
    const uint8_t* decided = pruned ? decided_.ptr<uint8_t>(oy) : nullptr;
    if (pruned) decided_row(decided, roi_.width, disk, ring);
    if (!live_rows_[static_cast<size_t>(oy)]) continue;
    for (int dy = -pad_; dy <= pad_; ++dy) prefix_rows_[static_cast<size_t>(dy + pad_)] = prefix_.ptr<uint16_t>(oy + pad_ + dy);
    // The scored spans: the whole row, or the runs of undecided pixels, joined across gaps shorter
    // than kJoinGap (a decided pixel's exact response is as good as its stand-in, and a short span
    // costs its vector loop's set-up per disk row).
    for (int x0 = pruned ? next_of_kind(decided, 0, roi_.width, false) : 0; x0 < roi_.width;) {
      int x1 = roi_.width;
      if (pruned) {
        x1 = next_of_kind(decided, x0, roi_.width, true);
        for (int next = next_of_kind(decided, x1, roi_.width, false); next < roi_.width && next - x1 < kJoinGap;
             next = next_of_kind(decided, x1, roi_.width, false)) {
          x1 = next_of_kind(decided, next, roi_.width, true);
        }
        // Whole vectors: a 16-bit loop's scalar remainder would cost as much as the vectors.
        const int whole = std::min(roi_.width, (x1 - x0 + kLanes - 1) / kLanes * kLanes);
        x1 = std::min(roi_.width, x0 + whole);
        x0 = x1 - whole;
      }
      for (int which = 0; which < (outer == 2 ? 3 : 2); ++which) {
        const std::vector<int>& widths = half_widths_[which];
        const int r = static_cast<int>(widths.size()) - 1;
        uint16_t* out = row_sums_[which].data();
        std::fill(out, out + (x1 - x0), uint16_t{0});
        add_disk_sums(prefix_rows_.data() + (pad_ - r), widths.data(), r, pad_, x0, x1, out);
      }
      response_row(row_sums_[0].data(), row_sums_[1].data(), row_sums_[outer].data(), x1 - x0, disk_norm, ring_norm,
                   disk + x0, ring + x0);
      x0 = pruned ? next_of_kind(decided, x1, roi_.width, false) : roi_.width;
    }
  }
}

GLASSFUSE_SIMD_CLONES void SpeckleDetector::window_max(const cv::Mat& in, cv::Mat& out) {
  // The maximum over the (2k+1)^2 window clipped to the image, i.e. cv::dilate with a rectangle
  // (whose default border never wins), into reused buffers: cv::dilate allocates its filter engine
  // on every call. Separable, and each pass doubles the window, so a 11-wide window costs 4 passes.
  const int k = params_.peak_radius, rows = in.rows, cols = in.cols, window = 2 * k + 1;
  constexpr float kLow = -std::numeric_limits<float>::infinity();
  // Doubling: after the loop buf[i] holds the max of [i, i + span); one more max with the shifted
  // buffer covers [i, i + window).
  auto widen = [window](auto&& combine_shifted) {
    int span = 1;
    while (2 * span <= window) {
      combine_shifted(span);
      span *= 2;
    }
    return window - span;  // the last shift, 0 if the window is a power of two
  };
  padded_row_.resize(static_cast<size_t>(cols + 2 * k));
  row_max_.create(rows + 2 * k, cols, CV_32FC1);  // vertically padded, for the second pass
  for (int y = 0; y < k; ++y) {
    std::fill(row_max_.ptr<float>(y), row_max_.ptr<float>(y) + cols, kLow);
    std::fill(row_max_.ptr<float>(rows + k + y), row_max_.ptr<float>(rows + k + y) + cols, kLow);
  }
  float* __restrict buf = padded_row_.data();
  const int padded = cols + 2 * k;
  // Only the rows within k of a row with a scored pixel reach an output find_peaks reads.
  int live_ahead = 0;  // live rows in [y - k, y + k]
  for (int y = 0; y < std::min(k, rows); ++y) live_ahead += live_rows_[static_cast<size_t>(y)];
  for (int y = 0; y < rows; ++y) {
    if (y + k < rows) live_ahead += live_rows_[static_cast<size_t>(y + k)];
    if (y - k - 1 >= 0) live_ahead -= live_rows_[static_cast<size_t>(y - k - 1)];
    if (live_ahead == 0) {
      std::fill(row_max_.ptr<float>(y + k), row_max_.ptr<float>(y + k) + cols, kLow);
      continue;
    }
    std::fill(buf, buf + k, kLow);
    std::copy(in.ptr<float>(y), in.ptr<float>(y) + cols, buf + k);
    std::fill(buf + k + cols, buf + padded, kLow);
    const int last = widen([&](int span) {
      for (int i = 0; i + span < padded; ++i) buf[i] = std::max(buf[i], buf[i + span]);
    });
    float* __restrict dst = row_max_.ptr<float>(y + k);
    for (int x = 0; x < cols; ++x) dst[x] = std::max(buf[x], buf[x + last]);
  }
  const int padded_rows = rows + 2 * k;
  const int last = widen([&](int span) {
    for (int y = 0; y + span < padded_rows; ++y) {
      float* __restrict a = row_max_.ptr<float>(y);
      const float* __restrict b = row_max_.ptr<float>(y + span);
      for (int x = 0; x < cols; ++x) a[x] = std::max(a[x], b[x]);
    }
  });
  out.create(in.size(), CV_32FC1);
  for (int y = 0; y < rows; ++y) {
    if (!live_rows_[static_cast<size_t>(y)]) continue;  // not read
    const float* __restrict a = row_max_.ptr<float>(y);
    const float* __restrict b = row_max_.ptr<float>(y + last);
    float* __restrict dst = out.ptr<float>(y);
    for (int x = 0; x < cols; ++x) dst[x] = std::max(a[x], b[x]);
  }
}

GLASSFUSE_SIMD_CLONES void SpeckleDetector::find_peaks(const cv::Mat& response, std::vector<Peak>& peaks) {
  peaks.clear();
  if (!any_live_) return;  // every response is a stand-in outside the score window
  window_max(response, dilated_);
  const float lo = static_cast<float>(params_.score_min), hi = static_cast<float>(params_.score_max);
  // A vectorised pass marks the row's peaks in bytes; the marks are then read eight at a time
  // (next_of_kind), as most of a row holds none.
  const int cols = response.cols;
  peak_marks_.resize(static_cast<size_t>(cols));
  uint8_t* __restrict marks = peak_marks_.data();
  for (int y = 0; y < response.rows; ++y) {
    if (!live_rows_[static_cast<size_t>(y)]) continue;  // no pixel in the score window
    const float* __restrict r = response.ptr<float>(y);
    const float* __restrict d = dilated_.ptr<float>(y);
    for (int x = 0; x < cols; ++x) marks[x] = static_cast<uint8_t>((r[x] >= lo) & (r[x] <= hi) & (r[x] >= d[x]));
    for (int x = next_of_kind(marks, 0, cols, true); x < cols; x = next_of_kind(marks, x + 1, cols, true)) {
      peaks.push_back({r[x], x + roi_.x, y + roi_.y});
    }
  }
  // Plateaus of a 0/1 image give runs of equal maxima: keep the strongest, one per window.
  // Strongest first, ties in row-major order, which is the order they were found in: so one 64-bit
  // key per peak, the score's bits inverted (a score is >= 0, where IEEE bits order as the values
  // do) above its index, sorts them as (score desc, y, x) without a comparator's branches.
  sort_keys_.resize(peaks.size());
  for (size_t i = 0; i < peaks.size(); ++i) {
    uint32_t bits;
    std::memcpy(&bits, &peaks[i].score, sizeof bits);
    sort_keys_[i] = (static_cast<uint64_t>(~bits) << 32) | static_cast<uint64_t>(i);
  }
  std::sort(sort_keys_.begin(), sort_keys_.end());
  unsorted_peaks_.assign(peaks.begin(), peaks.end());
  for (size_t i = 0; i < peaks.size(); ++i) peaks[i] = unsorted_peaks_[static_cast<uint32_t>(sort_keys_[i])];
  // Strongest first, each kept peak claims the disk of peak_radius around it. The claims live in a
  // map, so checking a peak is O(1) instead of a scan of every peak kept so far.
  size_t kept = 0;
  const int rp = params_.peak_radius;
  claimed_.create(response.size(), CV_8UC1);
  set_zero(claimed_);
  for (size_t i = 0; i < peaks.size(); ++i) {
    const int cx = peaks[i].x - roi_.x, cy = peaks[i].y - roi_.y;
    if (claimed_.at<uint8_t>(cy, cx) != 0) continue;
    peaks[kept++] = peaks[i];
    for (int y = std::max(0, cy - rp); y <= std::min(response.rows - 1, cy + rp); ++y) {
      uint8_t* row = claimed_.ptr<uint8_t>(y);
      for (int x = std::max(0, cx - rp); x <= std::min(response.cols - 1, cx + rp); ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= rp * rp) row[x] = 1;
      }
    }
  }
  peaks.resize(kept);
}

cv::Point2f SpeckleDetector::plateau_centre(const Peak& peak) {
  // A speckle smaller than the disk leaves a plateau of equal response, of radius r_B - R, centred
  // on it: the plateau's centroid is the speckle's centre, where any one of its maxima is not.
  // The plateau is flood-filled (4-connected, within r_B of the peak), so an edge peak's one-pixel
  // plateau costs O(1) rather than a scan of the whole (2 r_B + 1)^2 window.
  // The centroid's sums are integers (exact in double whatever the order they are added in), so
  // any fill that finds the same pixels gives the same bits: the disk's rows as bits when the disk
  // is at most 64 px wide (every kernel of the bank, and the paper's r_B = 21), else by spans.
  if (2 * params_.r_bright + 1 <= 64) return plateau_centre_by_bits(peak);
  return plateau_centre_by_spans(peak);
}

namespace {

// Bit i set where row[i] >= level, for i in [0, n), n <= 64. SSE2 compares four at a time (the
// same comparison as the scalar one: responses are never NaN).
uint64_t plateau_row_bits(const float* row, int n, float level) {
  uint64_t bits = 0;
  int i = 0;
#if defined(__SSE2__)
  const __m128 threshold = _mm_set1_ps(level);
  for (; i + 4 <= n; i += 4) {
    bits |= static_cast<uint64_t>(_mm_movemask_ps(_mm_cmpge_ps(_mm_loadu_ps(row + i), threshold))) << i;
  }
#endif
  for (; i < n; ++i) bits |= static_cast<uint64_t>(row[i] >= level) << i;
  return bits;
}

}  // namespace

cv::Point2f SpeckleDetector::plateau_centre_by_bits(const Peak& peak) {
  // Row j of the disk (image row py - r + j) as bits: bit i is column px - r + i, set where the
  // pixel lies in the disk and the ROI and its response is at the plateau's level. A row's bits
  // are read when the fill first reaches it. A popped seed's run is the run of set bits around it
  // (two bit counts); the rows above and below take one seed per run of their unvisited plateau
  // bits under it. The same pixels as the span fill (the 4-connected plateau within the disk).
  const float level = peak.score - 1e-6f;
  const int r = params_.r_bright;
  const int px = peak.x - roi_.x, py = peak.y - roi_.y;
  const int x_left = px - r;
  const std::vector<int>& widths = half_widths_[0];
  uint64_t known = 0;  // bit j: row j's plateau bits are in plateau_bits_[j]
  auto row_bits = [&](int j) {
    if ((known >> j & 1) == 0) {
      known |= 1ull << j;
      const int y = py - r + j, w = widths[static_cast<size_t>(std::abs(j - r))];
      const int begin = std::max(0, px - w), end = std::min(roi_.width - 1, px + w);
      plateau_bits_[static_cast<size_t>(j)] =
          end >= begin ? plateau_row_bits(disk_response_.ptr<float>(y) + begin, end - begin + 1, level) << (begin - x_left) : 0;
      plateau_seen_[static_cast<size_t>(j)] = 0;
    }
    return plateau_bits_[static_cast<size_t>(j)];
  };
  const int j_first = std::max(0, r - py), j_last = std::min(2 * r, roi_.height - 1 - py + r);
  row_bits(r);
  plateau_bits_[static_cast<size_t>(r)] |= 1ull << r;  // the seed is taken whatever its response
  double sx = 0, sy = 0;
  int64_t n = 0;
  flood_.clear();
  flood_.push_back({r, r});  // (bit, row)
  while (!flood_.empty()) {
    const cv::Point seed = flood_.back();
    flood_.pop_back();
    const size_t j = static_cast<size_t>(seed.y);
    const int b = seed.x;
    if ((plateau_seen_[j] >> b & 1) != 0) continue;
    const uint64_t m = plateau_bits_[j];
    // Bit 63 is never set (2 r <= 62), so neither complement below is zero.
    const int up = __builtin_ctzll(~(m >> b));          // set bits from b upwards, b included
    const int down = __builtin_clzll(~(m << (63 - b)));  // set bits from b downwards, b included
    const int lo = b - down + 1, hi = b + up - 1;
    const uint64_t run = (~0ull >> (63 - hi)) & (~0ull << lo);
    plateau_seen_[j] |= run;
    const int x0 = x_left + lo, x1 = x_left + hi, y = py - r + seed.y;
    const int64_t span = x1 - x0 + 1;
    sx += static_cast<double>(span * (x0 + x1) / 2);
    sy += static_cast<double>(span * y);
    n += span;
    for (const int next : {seed.y - 1, seed.y + 1}) {
      if (next < j_first || next > j_last) continue;
      const uint64_t open = row_bits(next) & ~plateau_seen_[static_cast<size_t>(next)] & run;
      for (uint64_t starts = open & ~(open << 1); starts != 0; starts &= starts - 1) {
        flood_.push_back({__builtin_ctzll(starts), next});
      }
    }
  }
  return {static_cast<float>(sx / n) + static_cast<float>(roi_.x), static_cast<float>(sy / n) + static_cast<float>(roi_.y)};
}

cv::Point2f SpeckleDetector::plateau_centre_by_spans(const Peak& peak) {
  const float level = peak.score - 1e-6f;
  const int r = params_.r_bright;
  const int px = peak.x - roi_.x, py = peak.y - roi_.y;
  if (visit_generation_ == std::numeric_limits<int>::max()) {  // about to wrap: start the marks afresh
    set_zero(visited_);
    visit_generation_ = 0;
  }
  ++visit_generation_;
  // Span by span (scanline flood fill): each popped seed grows into its whole row run, and the
  // rows above and below are seeded once per run they share with it. Same pixels as a per-pixel
  // fill, a fraction of the pushes and checks. The disk is a row's x range (its half widths),
  // clipped to the ROI, so a pixel's test is its mark and its response.
  const std::vector<int>& widths = half_widths_[0];
  const int generation = visit_generation_;
  auto row_begin = [&](int y) { return std::max(0, px - widths[static_cast<size_t>(std::abs(y - py))]); };
  auto row_end = [&](int y) { return std::min(roi_.width - 1, px + widths[static_cast<size_t>(std::abs(y - py))]); };
  double sx = 0, sy = 0;
  int64_t n = 0;
  flood_.clear();
  flood_.push_back({px, py});
  while (!flood_.empty()) {
    const cv::Point seed = flood_.back();
    flood_.pop_back();
    int* mark = visited_.ptr<int>(seed.y);
    if (mark[seed.x] == generation) continue;
    const float* response = disk_response_.ptr<float>(seed.y);
    const int begin = row_begin(seed.y), end = row_end(seed.y);
    int x0 = seed.x, x1 = seed.x;
    while (x0 > begin && mark[x0 - 1] != generation && response[x0 - 1] >= level) --x0;
    while (x1 < end && mark[x1 + 1] != generation && response[x1 + 1] >= level) ++x1;
    for (int x = x0; x <= x1; ++x) mark[x] = generation;
    const int64_t span = x1 - x0 + 1;
    sx += static_cast<double>(span * (x0 + x1) / 2);
    sy += static_cast<double>(span * seed.y);
    n += span;
    for (const int y : {seed.y - 1, seed.y + 1}) {
      if (y < 0 || y >= roi_.height || std::abs(y - py) > r) continue;
      const int* next_mark = visited_.ptr<int>(y);
      const float* next_response = disk_response_.ptr<float>(y);
      const int last = std::min(x1, row_end(y));
      auto on_plateau = [&](int x) { return next_mark[x] != generation && next_response[x] >= level; };
      for (int x = std::max(x0, row_begin(y)); x <= last; ++x) {
        if (!on_plateau(x)) continue;
        flood_.push_back({x, y});  // one seed per run: skip the rest of this run
        while (x + 1 <= last && on_plateau(x + 1)) ++x;
      }
    }
  }
  return {static_cast<float>(sx / n) + static_cast<float>(roi_.x), static_cast<float>(sy / n) + static_cast<float>(roi_.y)};
}

const std::vector<SpeckleCandidate>& SpeckleDetector::detect(const cv::Mat& valid, const cv::Rect& roi) {
  score(valid, roi, true);
  find_peaks(disk_response_, disk_peaks_);
  find_peaks(ring_response_, ring_peaks_);
  candidates_.clear();
  // kDuplicateCell > 2 px: centres within 2 px lie in the same or a neighbouring cell.
  duplicate_cols_ = roi_.width / kDuplicateCell + 1;
  duplicate_rows_ = roi_.height / kDuplicateCell + 1;
  duplicate_head_.assign(static_cast<size_t>(duplicate_cols_) * static_cast<size_t>(duplicate_rows_), -1);
  duplicate_next_.clear();
  const int max_distance2 = params_.r_out * params_.r_out;
  // Ring peaks bucketed by row (edges give thousands of peaks), so each disk peak visits the rows
  // nearest first and stops at the first row farther than the best ring peak so far. The nearest
  // ring peak strictly within r_out wins, ties to the stronger (lower index), as a scan in strength
  // order would: the choice does not depend on the order rows are visited in.
  ring_row_start_.assign(static_cast<size_t>(roi_.height) + 1, 0);
  for (const Peak& ring : ring_peaks_) ++ring_row_start_[static_cast<size_t>(ring.y - roi_.y) + 1];
  for (size_t row = 1; row < ring_row_start_.size(); ++row) ring_row_start_[row] += ring_row_start_[row - 1];
  ring_by_row_.resize(ring_peaks_.size());
  ring_row_fill_.assign(ring_row_start_.begin(), ring_row_start_.end() - 1);
  for (size_t i = 0; i < ring_peaks_.size(); ++i) {
    ring_by_row_[static_cast<size_t>(ring_row_fill_[static_cast<size_t>(ring_peaks_[i].y - roi_.y)]++)] = static_cast<int>(i);
  }
  for (const Peak& disk : disk_peaks_) {
    if (candidates_.size() >= kMaxPairs) break;
    const Peak* nearest = nullptr;
    int best = max_distance2, best_rank = -1;  // strictly closer than r_out
    const int row = disk.y - roi_.y;
    for (int step = 0; step < 2 * params_.r_out - 1; ++step) {
      const int dy = (step + 1) / 2 * (step % 2 == 0 ? -1 : 1);  // 0, +1, -1, +2, -2, ...
      if (dy * dy > best) break;  // every later row is farther still
      const int y = row + dy;
      if (y < 0 || y >= roi_.height) continue;
      for (int k = ring_row_start_[static_cast<size_t>(y)]; k < ring_row_start_[static_cast<size_t>(y) + 1]; ++k) {
        const int index = ring_by_row_[static_cast<size_t>(k)];
        const Peak& ring = ring_peaks_[static_cast<size_t>(index)];
        const int dx = ring.x - disk.x;
        const int d2 = dx * dx + dy * dy;
        if (d2 < best || (d2 == best && nearest != nullptr && index < best_rank)) {
          best = d2;
          best_rank = index;
          nearest = &ring;
        }
      }
    }
    if (nearest == nullptr) continue;
    const cv::Point2f centre = plateau_centre(disk);
    // A centre within 2 px (L1) of a kept one is the same blob: the kept ones are bucketed in
    // cells of kDuplicateCell px, so only the 3 x 3 cells around the centre can hold such a one.
    const int cell_x = duplicate_cell(centre.x - static_cast<float>(roi_.x), duplicate_cols_);
    const int cell_y = duplicate_cell(centre.y - static_cast<float>(roi_.y), duplicate_rows_);
    bool duplicate = false;
    for (int y = std::max(0, cell_y - 1); y <= std::min(duplicate_rows_ - 1, cell_y + 1) && !duplicate; ++y) {
      for (int x = std::max(0, cell_x - 1); x <= std::min(duplicate_cols_ - 1, cell_x + 1) && !duplicate; ++x) {
        for (int k = duplicate_head_[static_cast<size_t>(y * duplicate_cols_ + x)]; k >= 0 && !duplicate;
             k = duplicate_next_[static_cast<size_t>(k)]) {
          const cv::Point2f& c = candidates_[static_cast<size_t>(k)].pixel;
          duplicate = std::abs(c.x - centre.x) + std::abs(c.y - centre.y) <= 2.f;
        }
      }
    }
    if (duplicate) continue;
    int& head = duplicate_head_[static_cast<size_t>(cell_y * duplicate_cols_ + cell_x)];
    duplicate_next_.push_back(head);
    head = static_cast<int>(candidates_.size());
    candidates_.push_back({centre, disk.score, nearest->score,
                           cv::Point2f(static_cast<float>(nearest->x), static_cast<float>(nearest->y)),
                           params_.r_bright});
  }
  return candidates_;
}


}  // namespace glassfuse
