#pragma once
// Connected components of a binary image, labelled by runs: the runs of one kind of pixel in each
// row, joined to the runs of the row above that touch them. Depth images are long runs, so this is
// far cheaper than labelling pixels, and the buffers are kept: a frame allocates only when it has
// more runs than any frame before it (cv::connectedComponents builds its tables on every call).
#include <cstdint>
#include <cstring>
#include <vector>
#include <opencv2/core.hpp>

namespace glassfuse {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the word scan reads pixel x + i from byte i");

// The first x in [x, end) where (row[x] != 0) == nonzero, else end. Eight pixels at a time: most
// words of a mask lie inside one run and are skipped whole. Inline: the run labelling, the closing
// and the detector call it once per run, and short runs made the call itself a large share.
inline int next_of_kind(const uint8_t* row, int x, int end, bool nonzero) {
  constexpr uint64_t kLow = 0x0101010101010101ull, kHigh = 0x8080808080808080ull;
  while (x + 8 <= end) {
    uint64_t word;
    std::memcpy(&word, row + x, sizeof word);
    // A set bit marks a byte of the kind looked for; the lowest one is exact in both cases (the
    // zero-byte test can only misflag bytes above a true zero byte).
    const uint64_t probe = nonzero ? word : ((word - kLow) & ~word & kHigh);
    if (probe != 0) return x + __builtin_ctzll(probe) / 8;
    x += 8;
  }
  while (x < end && (row[x] != 0) != nonzero) ++x;
  return x;
}

// A binary image as bits: bit x % 64 of word x / 64 of row y is set where pixel (x, y) is non-zero.
// A patch's two labellings (its blobs and its background, OuterContours) read their runs off the
// same bits, so the patch's bytes are read once rather than once per labelling, and a run's ends
// come from one count of trailing zeros per run rather than a scan.
class RowBits {
 public:
  void set(const cv::Mat& mask);  // CV_8UC1
  // `mask` (CV_8UC1) inside a one-pixel empty border: (rows + 2) x (cols + 2) bits, pixel (x, y)
  // at bit (x + 1, y + 1). The same bits as set() of the padded copy, without the copy.
  void set_padded(const cv::Mat& mask);
  // rows x cols bits, all clear, to be written by put().
  void reset(int rows, int cols);
  // Sets the bits of pixels (x + i, y), i < n, whose byte bytes[i] is non-zero (the others are
  // left as they are); the pixels must lie in the image.
  void put(int x, int y, const uint8_t* bytes, int n);
  bool test(int x, int y) const { return (row(y)[x >> 6] >> (x & 63) & 1) != 0; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  const uint64_t* row(int y) const { return bits_.data() + static_cast<size_t>(y) * static_cast<size_t>(words_); }
  int words_per_row() const { return words_; }

 private:
  std::vector<uint64_t> bits_;  // grown, never shrunk
  int rows_ = 0, cols_ = 0, words_ = 0;
};

class RunLabels {
 public:
  struct Run {
    int y, x0, x1;  // pixels [x0, x1) of row y
    int label;      // 1.., in the raster order of each component's first pixel
  };
  enum class Connectivity { kFour, kEight };

  // Labels the pixels of `mask` (CV_8UC1) that are non-zero (`nonzero` true) or zero (false).
  void label(const cv::Mat& mask, bool nonzero, Connectivity connectivity);
  // The same labels (the same runs, in the same order) from the image's bits.
  void label(const RowBits& mask, bool nonzero, Connectivity connectivity);

  const std::vector<Run>& runs() const { return runs_; }
  int count() const { return count_ - 1; }  // components; labels run from 1 to count()
  // Runs of row y are runs()[row_begin(y)] .. runs()[row_begin(y + 1) - 1].
  int row_begin(int y) const { return row_first_run_[static_cast<size_t>(y)]; }
  // The index in runs() of the first run (in raster order) of component `label`.
  int first_run(int label) const { return first_run_[static_cast<size_t>(label)]; }
  // The label at (x, y), 0 if that pixel is not of the labelled kind; O(log runs in the row).
  int label_at(int x, int y) const;
  // Writes the labels as an image (CV_32SC1, 0 = not labelled), as cv::connectedComponents does.
  void write(cv::Mat& labels, cv::Size size) const;

 private:
  int find(int run);
  void join(int rows, Connectivity connectivity);  // unites the runs of `rows` rows and numbers them
  std::vector<Run> runs_;
  std::vector<int> row_first_run_;  // per row, and one past the last row
  std::vector<int> parent_;         // union-find over runs
  std::vector<int> first_run_;      // per label (index 0 unused)
  int count_ = 1;
};

}  // namespace glassfuse
