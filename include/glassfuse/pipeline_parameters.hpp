#pragma once
// Every tunable number of the pipeline in one validated set. Defaults are the paper's (preset 3).
#include <string>

#include "glassfuse/circularity.hpp"
#include "glassfuse/empty_regions.hpp"
#include "glassfuse/empty_space.hpp"
#include "glassfuse/map/map_parameters.hpp"
#include "glassfuse/plane_cut.hpp"
#include "glassfuse/reprojection.hpp"
#include "glassfuse/roi.hpp"
#include "glassfuse/sonar_filter.hpp"
#include "glassfuse/speckle_cores.hpp"
#include "glassfuse/speckle_detector.hpp"
#include "glassfuse/speckle_incidence.hpp"
#include "glassfuse/tracker.hpp"

namespace glassfuse {

struct PipelineParameters {
  std::string preset = "preset3";
  SonarFilterParams sonar;
  RoiParams roi;
  SpeckleParams speckle;
  CoreParams cores;
  CircularityParams circularity;
  IncidenceParams incidence;
  EmptySpaceParams empty_space;
  TrackerParams tracker;
  EmptyRegionParams regions;
  PlaneCutParams plane_cut;
  ReprojectionParams reprojection;
  MapParams map;  // the pane map stage (src/map/), which runs on the pipeline's result
};

// The paper's presets ("Discussion and Limitations"): "preset1", "preset2", "preset3".
// Throws ParameterError for any other name.
PipelineParameters make_preset(const std::string& name);

// Cross-parameter rules (r_in < r_out, score_min < score_max, ...); throws ParameterError naming
// the first offending parameter. Single values are range-checked by the parameter table.
void validate(const PipelineParameters& params);

}  // namespace glassfuse
