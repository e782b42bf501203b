#pragma once
// What the simulator knows about each frame beyond the masks: the pane in view, how far and how
// turned it is, and the speckle it drew. Written as truth.csv (docs/dataset.md) so that eval can
// score by distance and angle.
#include <limits>
#include <string>

namespace glassfuse::sim {

struct FrameTruth {
  int index = 0;
  std::string pane;          // the pane with the most ground-truth pixels in the frame; empty = none
  int pane_object = -1;      // its index among the scene's objects
  int glass_pixels = 0;      // that pane's ground-truth pixels
  double distance_m = std::numeric_limits<double>::quiet_NaN();       // camera to the pane's plane, perpendicular
  double axis_distance_m = std::numeric_limits<double>::quiet_NaN();  // along the optical axis (NaN: not ahead)
  double yaw_deg = std::numeric_limits<double>::quiet_NaN();    // the pane's normal in the camera frame:
  double pitch_deg = std::numeric_limits<double>::quiet_NaN();  // 0/0 = head-on, +yaw = normal to the right
  bool speckle = false;      // its speckle was drawn (some valid pixel)
  double speckle_u = std::numeric_limits<double>::quiet_NaN();  // centre (mirror point), pixels
  double speckle_v = std::numeric_limits<double>::quiet_NaN();
  double speckle_radius_px = 0;  // nominal outer radius (before jitter and rim irregularity)
  double speckle_core_px = 0;    // nominal saturated core radius
  int speckle_valid_pixels = 0;
  int speckle_saturated_pixels = 0;
};

}  // namespace glassfuse::sim
