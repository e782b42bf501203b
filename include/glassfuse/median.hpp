#pragma once
// The median the tools report (per-frame times, depth errors, stamp gaps): the upper one of an even
// count, found in place in O(n).
#include <algorithm>
#include <vector>

namespace glassfuse {

// Reorders `values`, which must not be empty.
template <class T>
T median_in_place(std::vector<T>& values) {
  const auto middle = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace glassfuse
