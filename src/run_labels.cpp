#include "glassfuse/run_labels.hpp"

#include <algorithm>
#include <cstring>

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

  // Runs touch across rows when their columns overlap (4-connectivity) or also meet at a corner (8).
  const int reach = connectivity == Connectivity::kEight ? 1 : 0;
  parent_.resize(runs_.size());
  for (size_t i = 0; i < runs_.size(); ++i) parent_[i] = static_cast<int>(i);
  for (int y = 1; y < mask.rows; ++y) {
    int above = row_begin(y - 1);
    const int above_end = row_begin(y);
    for (int r = row_begin(y); r < row_begin(y + 1); ++r) {
      const Run& run = runs_[static_cast<size_t>(r)];
      while (above < above_end && runs_[static_cast<size_t>(above)].x1 + reach <= run.x0) ++above;
      // Every run above that touches this one; the last of them may also touch the next run here,
      // so `above` stays on it.
      for (int a = above; a < above_end && runs_[static_cast<size_t>(a)].x0 < run.x1 + reach; ++a) {
        const int ra = find(a), rr = find(r);
        // The smaller index stays the root: each component's root is its first run.
        if (ra != rr) parent_[static_cast<size_t>(std::max(ra, rr))] = std::min(ra, rr);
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
