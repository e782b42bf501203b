// CameraMotion (map/camera_motion.hpp): the camera's velocity in its own frame from the poses the
// map stage is given, which moves an old sonar reading to the frame's stamp.
#include <gtest/gtest.h>

#include <cmath>

#include "glassfuse/map/camera_motion.hpp"

namespace glassfuse {
namespace {

constexpr int64_t kFrameNs = 100'000'000;  // 10 Hz

// The camera yawed 90 deg to the right: its optical axis (z) is the world's +x.
CameraPose yawed_at(double x_m) {
  CameraPose pose;
  pose.position = {x_m, 0.5, 2.0};
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  return pose;
}

TEST(CameraMotion, VelocityIsInTheCameraFrame) {
  ASSERT_TRUE((yawed_at(0) .orientation * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  CameraMotion motion;
  EXPECT_TRUE(motion.update(yawed_at(0.0), 0).isZero()) << "one pose: no velocity";
  // 1.5 m/s along world +x is 1.5 m/s forward (camera +z); the world-frame vector would be +x.
  const Eigen::Vector3d v = motion.update(yawed_at(0.15), kFrameNs);
  EXPECT_TRUE(v.isApprox(Eigen::Vector3d(0, 0, 1.5), 1e-9)) << v.transpose();
}

TEST(CameraMotion, AHeldPoseMovesTheMeanByAFractionNotTwice) {
  CameraMotion motion;
  // 1 m/s forward; frame 3 gets frame 2's pose again (odometry late), frame 4 the true one.
  const double x[] = {0.0, 0.1, 0.2, 0.2, 0.4, 0.5};
  Eigen::Vector3d v;
  for (int i = 0; i < 6; ++i) {
    v = motion.update(yawed_at(x[i]), i * kFrameNs);
    if (i >= 2) {
      EXPECT_NEAR(v.z(), 1.0, 0.35) << "frame " << i;  // the last step alone: 0 at 3, 2 at 4
    }
  }
  EXPECT_NEAR(v.z(), 1.0, 1e-9) << "frames 0-5: the mean over 0.5 s";
}

TEST(CameraMotion, UnknownAfterAGapAJumpOrAStampGoingBack) {
  CameraMotion motion;
  motion.update(yawed_at(0.0), 0);
  EXPECT_TRUE(motion.update(yawed_at(0.5), 6 * kFrameNs).isZero()) << "0.6 s since the last pose";
  EXPECT_TRUE(motion.update(yawed_at(3.0), 7 * kFrameNs).isZero()) << "2.5 m in 0.1 s: a relocalised pose";
  EXPECT_TRUE(motion.update(yawed_at(3.1), 3 * kFrameNs).isZero()) << "a replay starting over";
  EXPECT_NEAR(motion.update(yawed_at(3.2), 4 * kFrameNs).z(), 1.0, 1e-9) << "then from the new start";
  motion.clear();
  EXPECT_TRUE(motion.update(yawed_at(3.3), 5 * kFrameNs).isZero()) << "cleared";
}

}  // namespace
}  // namespace glassfuse
