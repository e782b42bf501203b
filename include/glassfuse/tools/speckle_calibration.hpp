#pragma once
// `glassfuse calibrate-speckle`: the radius law of docs/pipeline.md (stage 3) fitted from a
// recording's confirmed speckles, so that sonar-sized kernels match the camera that flies.
#include <string>
#include <vector>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/pipeline_parameters.hpp"
#include "glassfuse/tools/offline.hpp"

namespace glassfuse::tools {

struct SpeckleObservation {
  int frame_index = 0;
  double distance_m = 0;    // camera to pane along its normal: the speckle's 3D distance
  double radius_px = 0;     // sqrt(area / pi) of the blob's outer contour, saturated core included
  double sonar_range_m = 0; // 0 when no reading was used
};

// Runs the pipeline in `multi` scale mode (so the current law cannot bias what is found) and
// returns every confirmed speckle.
std::vector<SpeckleObservation> collect_speckles(const io::Dataset& dataset, PipelineParameters params,
                                                 const Progress& progress = {});

struct RadiusLawFit {
  bool ok = false;
  std::string message;              // why not, or what was assumed
  double radius_at_1m_px = 0, exponent = 0;
  bool exponent_fitted = false;     // false: distances too close together, exponent kept
  double log_rms = 0;               // rms residual of log radius
  double tolerance = 0;             // suggested speckle.radius_tolerance
  size_t observations = 0;
  double min_distance_m = 0, max_distance_m = 0;
};

// Least squares of log R = log C - p log d. Needs `min_observations`; when the distances span less
// than a factor `min_span` the exponent cannot be told from the constant, so `fallback_exponent`
// is kept and only the constant is fitted.
RadiusLawFit fit_radius_law(const std::vector<SpeckleObservation>& observations, double fallback_exponent,
                            size_t min_observations = 5, double min_span = 1.4);

}  // namespace glassfuse::tools
