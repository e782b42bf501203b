#include "glassfuse/run_labels.hpp"

#include <algorithm>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace glassfuse {

int RunLabels::find(int run) {
  while (parent_[static_cast<size_t>(run)] != run) {
    parent_[static_cast<size_t>(run)] = parent_[static_cast<size_t>(parent_[static_cast<size_t>(run)])];
    run = parent_[static_cast<size_t>(run)];
  }
  return run;
}

void RunLabels::label(const cv::Mat& mask, bool nonzero, Connectivity connectivity) {
  CV_Assert(mask.type() == CV_8UC1);
  runs_.clear();
  row_first_run_.resize(static_cast<size_t>(mask.rows) + 1);
  for (int y = 0; y < mask.rows; ++y) {
    row_first_run_[static_cast<size_t>(y)] = static_cast<int>(runs_.size());
    const uint8_t* row = mask.ptr<uint8_t>(y);
    for (int x = next_of_kind(row, 0, mask.cols, nonzero); x < mask.cols;) {
      const int end = next_of_kind(row, x, mask.cols, !nonzero);
      runs_.push_back({y, x, end, 0});
      x = next_of_kind(row, end, mask.cols, nonzero);
    }
  }
  row_first_run_[static_cast<size_t>(mask.rows)] = static_cast<int>(runs_.size());
  join(mask.rows, connectivity);
}

namespace {

// Sixteen pixels' bytes (pixel x + i at p[i]) to sixteen bits (pixel x + i in bit i).
inline uint64_t run_labels_nonzero_bits16(const uint8_t* p) {
#if defined(__SSE2__)
  const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  return static_cast<uint16_t>(~_mm_movemask_epi8(_mm_cmpeq_epi8(bytes, _mm_setzero_si128())));
#else
  // Each byte folded onto its lowest bit, then one multiplication gathers the lowest bits into the
  // top byte (byte i's bit, times byte 7 - i of the constant, lands on bit 56 + i; no other
  // product reaches the top byte nor carries into it: their positions 8 i + 7 j + 7 are distinct).
  uint64_t bits = 0;
  for (int half = 0; half < 2; ++half) {
    uint64_t word;
    std::memcpy(&word, p + 8 * half, sizeof word);
    word |= word >> 4;
    word |= word >> 2;
    word |= word >> 1;
    bits |= (((word & 0x0101010101010101ull) * 0x0102040810204080ull) >> 56) << (8 * half);
  }
  return bits;
#endif
}

}  // namespace

void RowBits::reset(int rows, int cols) {
  rows_ = rows;
  cols_ = cols;
  words_ = (cols + 63) / 64;
  const size_t needed = static_cast<size_t>(rows_) * static_cast<size_t>(words_);
  if (bits_.size() < needed) bits_.resize(needed);
  std::fill(bits_.begin(), bits_.begin() + static_cast<std::ptrdiff_t>(needed), 0ull);
}

void RowBits::set(const cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1);
  rows_ = mask.rows;
  cols_ = mask.cols;
  words_ = (mask.cols + 63) / 64;
  const size_t needed = static_cast<size_t>(rows_) * static_cast<size_t>(words_);
  if (bits_.size() < needed) bits_.resize(needed);
  for (int y = 0; y < rows_; ++y) {
    const uint8_t* in = mask.ptr<uint8_t>(y);
    uint64_t* out = bits_.data() + static_cast<size_t>(y) * static_cast<size_t>(words_);
    for (int w = 0; w < words_; ++w) out[w] = 0;
    int x = 0;
    for (; x + 16 <= cols_; x += 16) out[x / 64] |= run_labels_nonzero_bits16(in + x) << (x % 64);
    if (x < cols_ && cols_ >= 16) {
      // The row's last 16 pixels, shifted down to the ones not yet read: no read past the row.
      const int left = cols_ - x;
      out[x / 64] |= (run_labels_nonzero_bits16(in + cols_ - 16) >> (16 - left)) << (x % 64);
    } else {
      for (; x < cols_; ++x) out[x / 64] |= static_cast<uint64_t>(in[x] != 0) << (x % 64);
    }
  }
}

void RowBits::set_padded(const cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1);
  reset(mask.rows + 2, mask.cols + 2);
  for (int y = 0; y < mask.rows; ++y) put(1, y + 1, mask.ptr<uint8_t>(y), mask.cols);
}

void RowBits::put(int x, int y, const uint8_t* in, int n) {
  uint64_t* out = bits_.data() + static_cast<size_t>(y) * static_cast<size_t>(words_);
  // Sixteen pixels' bits go to bit x + i on: into one word, or split across two (a row's last
  // group may reach no second word: its bits past the row are zero).
  const int words = words_;
  auto put16 = [out, words](int bit, uint64_t bits16) {
    out[bit / 64] |= bits16 << (bit % 64);
    if (bit % 64 > 48 && bit / 64 + 1 < words) out[bit / 64 + 1] |= bits16 >> (64 - bit % 64);
  };
  int i = 0;
  for (; i + 16 <= n; i += 16) put16(x + i, run_labels_nonzero_bits16(in + i));
  if (i < n && n >= 16) {
    // The last 16 pixels, shifted down to the ones not yet read: no read past the row.
    put16(x + i, run_labels_nonzero_bits16(in + n - 16) >> (16 - (n - i)));
  } else {
    for (; i < n; ++i) out[(x + i) / 64] |= static_cast<uint64_t>(in[i] != 0) << ((x + i) % 64);
  }
}

void RunLabels::label(const RowBits& mask, bool nonzero, Connectivity connectivity) {
  runs_.clear();
  row_first_run_.resize(static_cast<size_t>(mask.rows()) + 1);
  const int words = mask.words_per_row();
  // The bits past the row's end are not pixels: cleared, whichever kind is labelled.
  const uint64_t last_valid = mask.cols() % 64 == 0 ? ~0ull : (1ull << (mask.cols() % 64)) - 1;
  for (int y = 0; y < mask.rows(); ++y) {
    row_first_run_[static_cast<size_t>(y)] = static_cast<int>(runs_.size());
    const uint64_t* row = mask.row(y);
    size_t open = runs_.size();  // the first run of the row not yet given its end
    uint64_t before = 0;         // the pixel before the word's first one, in bit 0
    for (int w = 0; w < words; ++w) {
      uint64_t bits = nonzero ? row[w] : ~row[w];
      if (w == words - 1) bits &= last_valid;
      const uint64_t shifted = (bits << 1) | before;  // bit i: pixel i - 1 of the kind
      // A run starts where a pixel of the kind follows one that is not, and ends (exclusive)
      // where a pixel not of the kind follows one that is; runs open and close in order.
      for (uint64_t starts = bits & ~shifted; starts != 0; starts &= starts - 1) {
        runs_.push_back({y, w * 64 + __builtin_ctzll(starts), mask.cols(), 0});
      }
      for (uint64_t ends = ~bits & shifted; ends != 0; ends &= ends - 1) {
        runs_[open++].x1 = w * 64 + __builtin_ctzll(ends);
      }
      before = bits >> 63;
    }
    // A run reaching the row's end keeps x1 = cols, as pushed.
  }
  row_first_run_[static_cast<size_t>(mask.rows())] = static_cast<int>(runs_.size());
  join(mask.rows(), connectivity);
}

void RunLabels::join(int rows, Connectivity connectivity) {
  // Runs touch across rows when their columns overlap (4-connectivity) or also meet at a corner (8).
  const int reach = connectivity == Connectivity::kEight ? 1 : 0;
  parent_.resize(runs_.size());
  for (size_t i = 0; i < runs_.size(); ++i) parent_[i] = static_cast<int>(i);
  for (int y = 1; y < rows; ++y) {
    int above = row_begin(y - 1);
    const int above_end = row_begin(y);
    for (int r = row_begin(y); r < row_begin(y + 1); ++r) {
      const Run& run = runs_[static_cast<size_t>(r)];
      while (above < above_end && runs_[static_cast<size_t>(above)].x1 + reach <= run.x0) ++above;
      // Every run above that touches this one; the last of them may also touch the next run here,
      // so `above` stays on it.
      // Only this run's own turn unites it, so it is its own root until then, and the root it
      // joins is then known without a search: one find per run above, not two.
      int rr = r;
      for (int a = above; a < above_end && runs_[static_cast<size_t>(a)].x0 < run.x1 + reach; ++a) {
        const int ra = find(a);
        // The smaller index stays the root: each component's root is its first run.
        if (ra != rr) {
          parent_[static_cast<size_t>(std::max(ra, rr))] = std::min(ra, rr);
          rr = std::min(ra, rr);
        }
      }
    }
  }
  count_ = 1;
  first_run_.resize(1);
  for (size_t i = 0; i < runs_.size(); ++i) {
    const int root = find(static_cast<int>(i));
    if (root == static_cast<int>(i)) {
      runs_[i].label = count_++;
      first_run_.push_back(root);
    } else {
      runs_[i].label = runs_[static_cast<size_t>(root)].label;
    }
  }
}

int RunLabels::label_at(int x, int y) const {
  if (y < 0 || y + 1 >= static_cast<int>(row_first_run_.size())) return 0;
  const auto first = runs_.begin() + row_begin(y), last = runs_.begin() + row_begin(y + 1);
  const auto it = std::upper_bound(first, last, x, [](int value, const Run& run) { return value < run.x1; });
  return it != last && it->x0 <= x ? it->label : 0;
}

void RunLabels::write(cv::Mat& labels, cv::Size size) const {
  CV_Assert(static_cast<int>(row_first_run_.size()) == size.height + 1);
  labels.create(size, CV_32SC1);
  for (int y = 0; y < size.height; ++y) {
    int* out = labels.ptr<int>(y);
    int x = 0;
    for (int r = row_begin(y); r < row_begin(y + 1); ++r) {
      const Run& run = runs_[static_cast<size_t>(r)];
      std::fill(out + x, out + run.x0, 0);
      std::fill(out + run.x0, out + run.x1, run.label);
      x = run.x1;
    }
    std::fill(out + x, out + size.width, 0);
  }
}

}  // namespace glassfuse
