#pragma once
// The camera's velocity from the poses the map stage is given, one per frame: what moves an old
// sonar reading to the frame's stamp (docs/map.md, stage 4). The mean over the last kWindowS of
// poses, not the last step: PoseHistory::at holds the newest pose for a frame past it (odometry
// lagging or slower than the camera), and one held pose would read as no motion, then as twice it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <Eigen/Core>

#include "glassfuse/map/camera_pose.hpp"

namespace glassfuse {

class CameraMotion {
 public:
  static constexpr double kWindowS = 0.5;      // poses older than this say little about now
  static constexpr double kMaxSpeedMps = 10.0;  // faster: a pose jumped (relocalised), not flown

  // Adds the frame's pose (stamped `stamp_ns`) and returns the camera's velocity in the camera
  // frame of `pose`, m/s; zero when unknown: the first pose, none other within kWindowS, or faster
  // than kMaxSpeedMps. A stamp going backwards (a replayed recording) starts the history anew.
  Eigen::Vector3d update(const CameraPose& pose, int64_t stamp_ns);
  void clear() { count_ = 0; }

 private:
  struct Sample {
    int64_t stamp_ns = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
  };
  std::array<Sample, 32> ring_{};  // the last poses, oldest at head_; no allocation per frame
  size_t head_ = 0, count_ = 0;
};

}  // namespace glassfuse
