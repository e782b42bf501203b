#include "glassfuse/pipeline_parameters.hpp"

#include <sstream>

#include "glassfuse/errors.hpp"

namespace glassfuse {

namespace {
std::string shown(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}
}  // namespace

PipelineParameters make_preset(const std::string& name) {
  PipelineParameters params;  // defaults are preset 3
  params.preset = name;
  if (name == "preset3") {
    // Vicon experiments: circularity 0.5, empty 0.3, sonar filter on.
    return params;
  }
  if (name == "preset2") {
    // Real-world experiments: stricter circularity 0.56 and empty 0.07, sonar filter on.
    params.circularity.threshold = 0.56;
    params.empty_space.threshold = 0.07;
    return params;
  }
  if (name == "preset1") {
    // Single panes without occlusion: no sonar filter. The paper gives no thresholds for it; we
    // take preset 2's strict ones (a clear scene needs no tolerance) so that preset 1 differs from
    // the ablation's "preset 3 without sonar". See docs/pipeline.md.
    params.sonar.enabled = false;
    params.circularity.threshold = 0.56;
    params.empty_space.threshold = 0.07;
    return params;
  }
  throw ParameterError("preset", "'" + name + "' is not a preset (allowed: preset1, preset2, preset3)");
}

void validate(const PipelineParameters& p) {
  if (p.speckle.r_in >= p.speckle.r_out) {
    throw ParameterError("speckle.r_in", std::to_string(p.speckle.r_in) + " must be < speckle.r_out (" +
                                             std::to_string(p.speckle.r_out) + ")");
  }
  if (p.speckle.score_min >= p.speckle.score_max) {
    throw ParameterError("speckle.score_min", shown(p.speckle.score_min) + " must be < speckle.score_max (" +
                                                  shown(p.speckle.score_max) + ")");
  }
  if (p.speckle.min_radius_px >= p.speckle.max_radius_px) {
    throw ParameterError("speckle.min_radius_px", shown(p.speckle.min_radius_px) + " must be < speckle.max_radius_px (" +
                                                      shown(p.speckle.max_radius_px) + ")");
  }
  if (p.circularity.patch_radius < p.speckle.r_out) {
    throw ParameterError("circularity.patch_radius", std::to_string(p.circularity.patch_radius) +
                                                         " must be >= speckle.r_out (" +
                                                         std::to_string(p.speckle.r_out) + ")");
  }
}

}  // namespace glassfuse
