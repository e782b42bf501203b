#pragma once
// The camera's pose in the world (odometry), and the recent poses to match each frame by stamp.
// Camera axes as the depth image's: x right, y down, z forward.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

namespace glassfuse {

struct CameraPose {
  int64_t stamp_ns = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();                 // camera centre in the world, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();     // camera -> world
};

// False for NaN/inf components or a quaternion far from unit length (> 1 % off); such a pose is
// refused (counted by the caller), never used.
bool valid_pose(const CameraPose& pose);

class PoseHistory {
 public:
  explicit PoseHistory(size_t capacity = 256);

  // Poses may arrive out of order; each is kept in stamp order, the oldest falls out when full.
  // The quaternion is normalised on the way in.
  void push(const CameraPose& pose);

  // The pose at `stamp_ns`: interpolated (linear position, slerp orientation) between the two poses
  // around it, or the nearest one when the stamp lies outside them (no extrapolation). nullopt when
  // there is no pose or the pose(s) used lie further than `max_age_ns` from the stamp.
  std::optional<CameraPose> at(int64_t stamp_ns, int64_t max_age_ns) const;
  bool empty() const { return poses_.empty(); }
  void clear() { poses_.clear(); }

 private:
  size_t capacity_;
  std::vector<CameraPose> poses_;  // ascending stamps
};

}  // namespace glassfuse
