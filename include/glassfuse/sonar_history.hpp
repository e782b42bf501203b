#pragma once
// The recent sonar readings, to match each frame with the newest reading taken at or before its
// stamp. The node and `glassfuse process` use this same rule, so offline results equal online ones.
#include <cstddef>
#include <optional>
#include <vector>

#include "glassfuse/depth_image.hpp"

namespace glassfuse {

class SonarHistory {
 public:
  explicit SonarHistory(size_t capacity = 64);

  // Readings may arrive out of order; each is kept in stamp order. The oldest falls out when full.
  void push(const SonarReading& reading);
  // The newest reading with stamp <= frame_stamp_ns; nullopt if there is none. Its age is for the
  // pipeline to judge (it reports stale readings as such).
  std::optional<SonarReading> at_or_before(int64_t frame_stamp_ns) const;
  std::optional<SonarReading> newest() const;
  void clear() { readings_.clear(); }

 private:
  size_t capacity_;
  std::vector<SonarReading> readings_;  // ascending stamps
};

}  // namespace glassfuse
