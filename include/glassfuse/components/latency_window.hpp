#pragma once
// The last N processing times, for the p50/p99 the diagnostics report. Fixed storage: recording a
// sample never allocates.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "glassfuse/median.hpp"

namespace glassfuse {

class LatencyWindow {
 public:
  explicit LatencyWindow(size_t capacity = 256) : samples_(capacity), scratch_(capacity) {}

  void add(double value) {
    samples_[next_] = value;
    next_ = (next_ + 1) % samples_.size();
    count_ = std::min(count_ + 1, samples_.size());
  }

  // The q-quantile (0..1, nearest rank) of the samples held; 0 when empty.
  double quantile(double q) {
    if (count_ == 0) return 0;
    std::copy(samples_.begin(), samples_.begin() + static_cast<long>(count_), scratch_.begin());
    const size_t rank = std::min(count_ - 1, static_cast<size_t>(q * static_cast<double>(count_)));
    return value_of_rank(scratch_.begin(), scratch_.begin() + static_cast<long>(count_), rank);
  }
  size_t size() const { return count_; }

 private:
  std::vector<double> samples_, scratch_;
  size_t next_ = 0, count_ = 0;
};

}  // namespace glassfuse
