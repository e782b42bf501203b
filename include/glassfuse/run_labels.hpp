#pragma once
// Connected components of a binary image, labelled by runs: the runs of one kind of pixel in each
// row, joined to the runs of the row above that touch them. Depth images are long runs, so this is
// far cheaper than labelling pixels, and the buffers are kept: a frame allocates only when it has
// more runs than any frame before it (cv::connectedComponents builds its tables on every call).
#include <cstdint>
#include <vector>
#include <opencv2/core.hpp>

namespace glassfuse {

// The first x in [x, end) where (row[x] != 0) == nonzero, else end. Eight pixels at a time: most
// words of a mask lie inside one run and are skipped whole.
int next_of_kind(const uint8_t* row, int x, int end, bool nonzero);

class RunLabels {
 public:
  struct Run {
    int y, x0, x1;  // pixels [x0, x1) of row y
    int label;      // 1.., in the raster order of each component's first pixel
  };
  enum class Connectivity { kFour, kEight };

  // Labels the pixels of `mask` (CV_8UC1) that are non-zero (`nonzero` true) or zero (false).
  void label(const cv::Mat& mask, bool nonzero, Connectivity connectivity);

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
  std::vector<Run> runs_;
  std::vector<int> row_first_run_;  // per row, and one past the last row
  std::vector<int> parent_;         // union-find over runs
  std::vector<int> first_run_;      // per label (index 0 unused)
  int count_ = 1;
};

}  // namespace glassfuse
