#include "glassfuse/speckle_size.hpp"

#include <cmath>

#include "glassfuse/speckle_scales.hpp"

namespace glassfuse {

double speckle_distance_m(const SpeckleBlob& blob, const CameraIntrinsics& k) {
  const double x = (blob.centroid.x - k.cx) / k.fx, y = (blob.centroid.y - k.cy) / k.fy;
  return blob.depth_m * std::sqrt(1.0 + x * x + y * y);
}

double speckle_radius_px(const SpeckleBlob& blob) { return std::sqrt(std::max(0.f, blob.area_px) / M_PI); }

bool speckle_size_follows_law(const SpeckleBlob& blob, const CameraIntrinsics& k, const SpeckleParams& params) {
  if (params.scale_mode != ScaleMode::kSonar) return true;
  const double distance = speckle_distance_m(blob, k);
  if (!(distance > 0)) return true;  // defensive: a found blob has returns (CircularityCheck)
  // As lenient as the kernels a sonar range chooses: a scale within radius_tolerance of R, whose
  // kernel holds speckles up to one bank step from its own radius.
  const double tolerance = params.radius_tolerance * speckle_bank_step(params);
  const double expected = expected_speckle_radius_px(params, distance), radius = speckle_radius_px(blob);
  return radius >= expected / tolerance && radius <= expected * tolerance;
}

}  // namespace glassfuse
