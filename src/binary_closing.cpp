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

GLASSFUSE_SIMD_CLONES void BinaryClosing::filter(const cv::Mat& in, bool erode, MatBuffer& buffer, cv::Mat& out) {
  // Row spans first: rows_[w] is `in` dilated (eroded) along x by [-w, w], grown one pixel at a
  // time; then each output row combines the 2r+1 rows under the kernel, each by its own span.
  // Byte-wise OR / AND over whole rows, which the compiler vectorises.
  const int w = in.cols, h = in.rows;
  // Grown, never shrunk: a smaller radius must not free the buffers a larger one will need again.
  if (rows_.size() < static_cast<size_t>(radius_) + 1) {
    rows_.resize(static_cast<size_t>(radius_) + 1);
    row_buffers_.resize(rows_.size());
  }
  rows_[0] = row_buffers_[0].view(in.size(), CV_8UC1);
  for (int y = 0; y < h; ++y) {
    const uint8_t* src = in.ptr<uint8_t>(y);
    uint8_t* dst = rows_[0].ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x) dst[x] = src[x] != 0 ? 255 : 0;
  }
  for (int span = 1; span <= radius_; ++span) {
    const cv::Mat& narrower = rows_[static_cast<size_t>(span) - 1];
    cv::Mat& wider = rows_[static_cast<size_t>(span)];
    wider = row_buffers_[static_cast<size_t>(span)].view(in.size(), CV_8UC1);
    for (int y = 0; y < h; ++y) {
      const uint8_t* n = narrower.ptr<uint8_t>(y);
      uint8_t* o = wider.ptr<uint8_t>(y);
      if (erode) {  // outside the patch is empty, so the end pixels erode away
        o[0] = 0;
        for (int x = 1; x + 1 < w; ++x) o[x] = n[x - 1] & n[x] & n[x + 1];
        if (w > 1) o[w - 1] = 0;
      } else {
        if (w == 1) {
          o[0] = n[0];
          continue;
        }
        o[0] = n[0] | n[1];
        for (int x = 1; x + 1 < w; ++x) o[x] = n[x - 1] | n[x] | n[x + 1];
        o[w - 1] = n[w - 2] | n[w - 1];
      }
    }
  }
  out = buffer.view(in.size(), CV_8UC1);
  for (int y = 0; y < h; ++y) {
    uint8_t* o = out.ptr<uint8_t>(y);
    if (erode) {
      // The erosion is empty where the kernel reaches outside the patch: in the rows within the
      // radius of its top and bottom, and (the centre row's span is the whole radius) in the
      // columns within the radius of its sides. Only the pixels between are combined.
      std::fill(o, o + w, 0);
      const int x0 = radius_, x1 = w - radius_;
      if (y < radius_ || y + radius_ >= h || x1 <= x0) continue;
      std::fill(o + x0, o + x1, 255);
      for (int row = 0; row <= 2 * radius_; ++row) {
        const uint8_t* r = rows_[static_cast<size_t>(half_width_[static_cast<size_t>(row)])].ptr<uint8_t>(y + row - radius_);
        for (int x = x0; x < x1; ++x) o[x] &= r[x];
      }
      continue;
    }
    std::fill(o, o + w, 0);
    for (int row = 0; row <= 2 * radius_; ++row) {
      const int yy = y + row - radius_;
      if (yy < 0 || yy >= h) continue;  // outside the patch is empty
      const uint8_t* r = rows_[static_cast<size_t>(half_width_[static_cast<size_t>(row)])].ptr<uint8_t>(yy);
      for (int x = 0; x < w; ++x) o[x] |= r[x];
    }
  }
}

const cv::Mat& BinaryClosing::apply(const cv::Mat& in, int radius) {
  CV_Assert(in.type() == CV_8UC1 && radius >= 0);
  set_radius(radius);
  closed_ = closed_buffer_.view(in.size(), CV_8UC1);
  set_zero(closed_);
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
  if (x1 < 0) return closed_;
  const cv::Rect box = cv::Rect(x0 - radius, y0 - radius, x1 - x0 + 1 + 2 * radius, y1 - y0 + 1 + 2 * radius) &
                       cv::Rect(0, 0, in.cols, in.rows);
  filter(in(box), false, dilated_buffer_, dilated_);
  filter(dilated_, true, box_buffer_, closed_box_);
  closed_box_.copyTo(closed_(box));
  return closed_;
}

}  // namespace glassfuse
