#pragma once
// Order statistics the tools and the diagnostics report (per-frame times, depth errors, stamp
// gaps, latency quantiles), found in place in O(n).
#include <algorithm>
#include <cstddef>
#include <iterator>
#include <vector>

namespace glassfuse {

// The value of 0-based rank `rank` in [first, last), which it reorders; rank < last - first.
template <class It>
typename std::iterator_traits<It>::value_type value_of_rank(It first, It last, size_t rank) {
  const It nth = first + static_cast<typename std::iterator_traits<It>::difference_type>(rank);
  std::nth_element(first, nth, last);
  return *nth;
}

// The median, the upper one of an even count. Reorders `values`, which must not be empty.
template <class T>
T median_in_place(std::vector<T>& values) {
  return value_of_rank(values.begin(), values.end(), values.size() / 2);
}

}  // namespace glassfuse
