#include "glassfuse/binary_closing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "glassfuse/run_labels.hpp"
#include "glassfuse/simd_clones.hpp"

namespace glassfuse {

namespace {

// The last non-zero byte of row[first, end), row[first] being non-zero; eight bytes at a time from
// the end (the highest set byte of a little-endian word is its last).
int last_set(const uint8_t* row, int first, int end) {
  int x = end;
  while (x - 8 >= first) {
    uint64_t word;
    std::memcpy(&word, row + x - 8, sizeof word);
    if (word != 0) return x - 8 + (63 - __builtin_clzll(word)) / 8;
    x -= 8;
  }
  while (row[x - 1] == 0) --x;
  return x - 1;
}

}  // namespace

void BinaryClosing::set_radius(int radius) {
  if (radius == radius_) return;
  // cv::getStructuringElement(MORPH_ELLIPSE)'s rows: each a span centred on the anchor, of half
  // width round(r sqrt(1 - dy^2 / r^2)) (test_outer_contours checks the closing against OpenCV's).
  half_width_.resize(static_cast<size_t>(2 * radius + 1));
  for (int row = 0; row <= 2 * radius; ++row) {
    const int dy = row - radius;
    const double fraction = radius > 0 ? static_cast<double>(radius * radius - dy * dy) / (radius * radius) : 0.0;
    half_width_[static_cast<size_t>(row)] = cvRound(radius * std::sqrt(fraction));
  }
  radius_ = radius;
}

// The passes run on contiguous w x h buffers, each as one loop over the whole patch rather than a
// short loop per row (a patch is ~85 px wide: per-row loops spent much of their time in set-up and
// scalar tails). A pass along x reads across row ends, so each row's two end pixels are then
// written by the per-row rule; a pass over the kernel's rows is a shift by whole rows.
GLASSFUSE_SIMD_CLONES void BinaryClosing::filter(const uint8_t* in, int w, int h, bool erode, uint8_t* __restrict out) {
  // Row spans first: rows_[s] is `in` dilated (eroded) along x by [-s, s], grown one pixel at a
  // time; then each output row combines the 2r+1 rows under the kernel, each by its own span.
  // Byte-wise OR / AND, which the compiler vectorises.
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  // Grown, never shrunk: a smaller radius must not free the buffers a larger one will need again.
  if (rows_.size() < static_cast<size_t>(radius_) + 1) rows_.resize(static_cast<size_t>(radius_) + 1);
  for (auto& row : rows_) {
    if (row.size() < n) row.resize(n);
  }
  {
    uint8_t* __restrict dst = rows_[0].data();
    for (size_t i = 0; i < n; ++i) dst[i] = in[i] != 0 ? 255 : 0;
  }
  for (int span = 1; span <= radius_; ++span) {
    const uint8_t* __restrict nr = rows_[static_cast<size_t>(span) - 1].data();
    uint8_t* __restrict o = rows_[static_cast<size_t>(span)].data();
    if (n >= 3) {
      if (erode) {
        for (size_t i = 1; i + 1 < n; ++i) o[i] = nr[i - 1] & nr[i] & nr[i + 1];
      } else {
        for (size_t i = 1; i + 1 < n; ++i) o[i] = nr[i - 1] | nr[i] | nr[i + 1];
      }
    }
    for (int y = 0; y < h; ++y) {  // each row's ends: outside the patch is empty
      const size_t a = static_cast<size_t>(y) * static_cast<size_t>(w), b = a + static_cast<size_t>(w) - 1;
      if (erode) {  // the end pixels erode away
        o[a] = 0;
        o[b] = 0;
      } else if (w == 1) {
        o[a] = nr[a];
      } else {
        o[a] = nr[a] | nr[a + 1];
        o[b] = nr[b - 1] | nr[b];
      }
    }
  }
  std::memset(out, 0, n);
  const size_t width = static_cast<size_t>(w);
  if (erode) {
    // The erosion is empty where the kernel reaches outside the patch: in the rows within the
    // radius of its top and bottom, and (the centre row's span is the whole radius) in the
    // columns within the radius of its sides. Rows [r, h - r) are combined whole, then those
    // columns cleared.
    const int x0 = radius_, x1 = w - radius_;
    if (x1 <= x0 || h <= 2 * radius_) return;
    const size_t first = static_cast<size_t>(radius_) * width, last = static_cast<size_t>(h - radius_) * width;
    std::memset(out + first, 255, last - first);
    for (int row = 0; row <= 2 * radius_; ++row) {
      // Output pixel i reads pixel i + (row - r) w of the kernel row's image (within it: i >= r w).
      const uint8_t* __restrict r = rows_[static_cast<size_t>(half_width_[static_cast<size_t>(row)])].data() +
                                    (first + static_cast<size_t>(row) * width - static_cast<size_t>(radius_) * width);
      uint8_t* __restrict o = out + first;
      for (size_t i = 0; i < last - first; ++i) o[i] &= r[i];
    }
    for (int y = radius_; y < h - radius_; ++y) {
      uint8_t* o = out + static_cast<size_t>(y) * width;
      std::memset(o, 0, static_cast<size_t>(x0));
      std::memset(o + x1, 0, static_cast<size_t>(w - x1));
    }
    return;
  }
  for (int row = 0; row <= 2 * radius_; ++row) {
    const int dy = row - radius_;
    // Output rows whose row y + dy lies in the patch; outside the patch is empty.
    const int y0 = std::max(0, -dy), y1 = std::min(h, h - dy);
    if (y1 <= y0) continue;
    const uint8_t* __restrict r = rows_[static_cast<size_t>(half_width_[static_cast<size_t>(row)])].data() +
                                  static_cast<size_t>(y0 + dy) * width;
    uint8_t* __restrict o = out + static_cast<size_t>(y0) * width;
    for (size_t i = 0; i < static_cast<size_t>(y1 - y0) * width; ++i) o[i] |= r[i];
  }
}

bool BinaryClosing::close_box(const cv::Mat& in, int radius, cv::Rect& box) {
  CV_Assert(in.type() == CV_8UC1 && radius >= 0);
  set_radius(radius);
  // Only the set pixels' box grown by the radius can change: outside it the dilation is empty, so
  // is the closing, and the erosion inside reads the empty rim exactly as the whole patch's would.
  int x0 = in.cols, x1 = -1, y0 = in.rows, y1 = -1;
  for (int y = 0; y < in.rows; ++y) {
    const uint8_t* row = in.ptr<uint8_t>(y);
    const int first = next_of_kind(row, 0, in.cols, true);  // eight bytes at a time
    if (first == in.cols) continue;
    const int last = last_set(row, first, in.cols);
    x0 = std::min(x0, first);
    x1 = std::max(x1, last);
    y0 = std::min(y0, y);
    y1 = y;
  }
  if (x1 < 0) return false;
  box = cv::Rect(x0 - radius, y0 - radius, x1 - x0 + 1 + 2 * radius, y1 - y0 + 1 + 2 * radius) &
        cv::Rect(0, 0, in.cols, in.rows);
  // The box's pixels into one contiguous buffer, dilated, then eroded.
  const size_t n = static_cast<size_t>(box.area());
  if (input_.size() < n) input_.resize(n);
  if (dilated_.size() < n) dilated_.resize(n);
  if (eroded_.size() < n) eroded_.resize(n);
  for (int y = 0; y < box.height; ++y) {
    std::memcpy(input_.data() + static_cast<size_t>(y) * box.width, in.ptr<uint8_t>(box.y + y) + box.x,
                static_cast<size_t>(box.width));
  }
  filter(input_.data(), box.width, box.height, false, dilated_.data());
  filter(dilated_.data(), box.width, box.height, true, eroded_.data());
  return true;
}

const cv::Mat& BinaryClosing::apply(const cv::Mat& in, int radius) {
  closed_ = closed_buffer_.view(in.size(), CV_8UC1);
  set_zero(closed_);
  cv::Rect box;
  if (!close_box(in, radius, box)) return closed_;
  for (int y = 0; y < box.height; ++y) {
    std::memcpy(closed_.ptr<uint8_t>(box.y + y) + box.x, eroded_.data() + static_cast<size_t>(y) * box.width,
                static_cast<size_t>(box.width));
  }
  return closed_;
}

const RowBits& BinaryClosing::apply_padded(const cv::Mat& in, int radius) {
  closed_bits_.reset(in.rows + 2, in.cols + 2);
  cv::Rect box;
  if (!close_box(in, radius, box)) return closed_bits_;
  for (int y = 0; y < box.height; ++y) {
    closed_bits_.put(box.x + 1, box.y + y + 1, eroded_.data() + static_cast<size_t>(y) * box.width, box.width);
  }
  return closed_bits_;
}

}  // namespace glassfuse
