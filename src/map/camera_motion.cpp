#include "glassfuse/map/camera_motion.hpp"

namespace glassfuse {

Eigen::Vector3d CameraMotion::update(const CameraPose& pose, int64_t stamp_ns) {
  const size_t capacity = ring_.size();
  if (count_ > 0 && stamp_ns <= ring_[(head_ + count_ - 1) % capacity].stamp_ns) count_ = 0;
  // The oldest pose within the window, before this one is added.
  const Sample* oldest = nullptr;
  for (size_t i = 0; i < count_; ++i) {
    const Sample& s = ring_[(head_ + i) % capacity];
    if (static_cast<double>(stamp_ns - s.stamp_ns) * 1e-9 <= kWindowS) {
      oldest = &s;
      break;
    }
  }
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  if (oldest != nullptr) {
    const Eigen::Vector3d world =
        (pose.position - oldest->position) / (static_cast<double>(stamp_ns - oldest->stamp_ns) * 1e-9);
    if (world.norm() <= kMaxSpeedMps) velocity = pose.orientation.conjugate() * world;
  }
  if (count_ == capacity) {
    head_ = (head_ + 1) % capacity;
    --count_;
  }
  ring_[(head_ + count_) % capacity] = {stamp_ns, pose.position};
  ++count_;
  return velocity;
}

}  // namespace glassfuse
