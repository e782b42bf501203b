#pragma once
// Stage 4a: a speckle's size follows its own distance. It is the illuminator mirrored by the pane,
// so its radius is the radius law's R(d) at the pane's distance d, which is the blob's own depth
// (docs/pipeline.md, "Size at its own distance"). A blob of returns that floats in empty space but
// is twice or half that size is something else: a column or a pole seen against open air, the
// end of a beam. With a sonar range the kernels were sized by it already; without one (no echo:
// open space) the whole bank is scored and this is the only size check.
#include "glassfuse/circularity.hpp"
#include "glassfuse/depth_image.hpp"
#include "glassfuse/speckle_detector.hpp"

namespace glassfuse {

// The blob's 3D distance: its mean depth along the ray through its centroid. For a speckle, the
// pane's distance (the speckle is the foot of the camera's perpendicular on the pane).
double speckle_distance_m(const SpeckleBlob& blob, const CameraIntrinsics& k);
// sqrt(area / pi) of its outer contour, the saturated core included.
double speckle_radius_px(const SpeckleBlob& blob);
// Whether the blob's radius lies within speckle.radius_tolerance, widened by one bank step
// (2^(1 / scales_per_octave): 1.6 x 1.26 = 2.0 by default), of R(its distance). Only the
// `sonar` scale mode judges it: `fixed` is the paper's single kernel, and `multi` is what
// calibrate-speckle runs so that the current law cannot bias what it finds.
bool speckle_size_follows_law(const SpeckleBlob& blob, const CameraIntrinsics& k, const SpeckleParams& params);

}  // namespace glassfuse
