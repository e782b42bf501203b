#include "glassfuse/sonar_history.hpp"

#include <algorithm>

namespace glassfuse {

SonarHistory::SonarHistory(size_t capacity) : capacity_(std::max<size_t>(1, capacity)) {
  readings_.reserve(capacity_ + 1);
}

void SonarHistory::push(const SonarReading& reading) {
  const auto position = std::upper_bound(readings_.begin(), readings_.end(), reading.stamp_ns,
                                         [](int64_t stamp, const SonarReading& r) { return stamp < r.stamp_ns; });
  readings_.insert(position, reading);
  if (readings_.size() > capacity_) readings_.erase(readings_.begin());
}

std::optional<SonarReading> SonarHistory::at_or_before(int64_t frame_stamp_ns) const {
  const auto after = std::upper_bound(readings_.begin(), readings_.end(), frame_stamp_ns,
                                      [](int64_t stamp, const SonarReading& r) { return stamp < r.stamp_ns; });
  if (after == readings_.begin()) return std::nullopt;
  return *(after - 1);
}

std::optional<SonarReading> SonarHistory::newest() const {
  if (readings_.empty()) return std::nullopt;
  return readings_.back();
}

}  // namespace glassfuse
