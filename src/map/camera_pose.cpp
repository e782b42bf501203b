#include "glassfuse/map/camera_pose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace glassfuse {

bool valid_pose(const CameraPose& pose) {
  const auto& q = pose.orientation.coeffs();
  return pose.position.allFinite() && q.allFinite() && std::abs(q.norm() - 1.0) <= 0.01;
}

PoseHistory::PoseHistory(size_t capacity) : capacity_(std::max<size_t>(2, capacity)) { poses_.reserve(capacity_ + 1); }

void PoseHistory::push(const CameraPose& pose) {
  CameraPose p = pose;
  p.orientation.normalize();
  const auto position = std::upper_bound(poses_.begin(), poses_.end(), p.stamp_ns,
                                         [](int64_t stamp, const CameraPose& q) { return stamp < q.stamp_ns; });
  poses_.insert(position, p);
  if (poses_.size() > capacity_) poses_.erase(poses_.begin());
}

std::optional<CameraPose> PoseHistory::at(int64_t stamp_ns, int64_t max_age_ns) const {
  if (poses_.empty()) return std::nullopt;
  const auto after = std::lower_bound(poses_.begin(), poses_.end(), stamp_ns,
                                      [](const CameraPose& q, int64_t stamp) { return q.stamp_ns < stamp; });
  auto near_enough = [&](const CameraPose& q) { return std::llabs(q.stamp_ns - stamp_ns) <= max_age_ns; };
  if (after != poses_.end() && after->stamp_ns == stamp_ns) return *after;
  if (after == poses_.begin() || after == poses_.end()) {
    const CameraPose& nearest = after == poses_.end() ? poses_.back() : poses_.front();
    if (!near_enough(nearest)) return std::nullopt;
    CameraPose held = nearest;
    held.stamp_ns = stamp_ns;
    return held;
  }
  const CameraPose& a = *(after - 1);
  const CameraPose& b = *after;
  // Both ends must be recent: a gap in the odometry is not bridged by interpolation.
  if (!near_enough(a) || !near_enough(b)) return std::nullopt;
  const double s = static_cast<double>(stamp_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  CameraPose out;
  out.stamp_ns = stamp_ns;
  out.position = a.position + s * (b.position - a.position);
  out.orientation = a.orientation.slerp(s, b.orientation);
  return out;
}

}  // namespace glassfuse
