#pragma once
// Stage 4b: a specular speckle faces the camera. The illuminator's mirror image returns only where
// the pane's normal lies along the pixel's ray, so the speckle's own returns lie on a plane
// perpendicular to its ray (second order across the spot). A diffuse patch seen obliquely (a
// sticker on the glass, a frame's corner) can be just as round and just as isolated, but its
// returns carry a first-order depth gradient. A plane is fitted to the blob's returns and the
// angle between its normal and the ray through the blob's centroid is measured (docs/pipeline.md).
#include <opencv2/core.hpp>

#include "glassfuse/circularity.hpp"
#include "glassfuse/depth_image.hpp"

namespace glassfuse {

struct IncidenceParams {
  double max_angle_deg = 30.0;  // largest angle between the blob's plane and its ray; 90 = off
  int min_returns = 12;         // fewer returns than this: not measured, the blob passes
};

struct BlobIncidence {
  bool measured = false;  // false: too few returns, or they lie on a line
  float angle_deg = 0;    // angle between the fitted plane's normal and the centroid's ray
  int returns = 0;
};

// `metric`: depth along the optical axis, CV_32FC1 metres, 0 (or NaN) = none. The blob's returns
// are taken as the pixels of its bounding box within `band_m` of its mean depth: this also takes a
// return in the box's corners, outside the blob's outline, if one lies within the band (a frame
// edge at the pane's depth); the empty-space check around the box makes that rare. Not yet fitted
// to the outline's own pixels.
BlobIncidence measure_incidence(const cv::Mat& metric, const SpeckleBlob& blob, double band_m,
                                const CameraIntrinsics& intrinsics, const IncidenceParams& params);

inline bool incidence_passes(const BlobIncidence& incidence, const IncidenceParams& params) {
  return !incidence.measured || incidence.angle_deg <= params.max_angle_deg;
}

}  // namespace glassfuse
