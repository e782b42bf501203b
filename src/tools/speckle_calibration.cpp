#include "glassfuse/tools/speckle_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "glassfuse/pipeline.hpp"
#include "glassfuse/speckle_size.hpp"
#include "glassfuse/tools/dataset_feed.hpp"

namespace glassfuse::tools {

std::vector<SpeckleObservation> collect_speckles(const io::Dataset& dataset, PipelineParameters params,
                                                 const Progress& progress) {
  params.speckle.scale_mode = ScaleMode::kMulti;
  Pipeline pipeline(params);
  DatasetFeed feed(dataset);
  std::vector<SpeckleObservation> out;
  const auto& frames = dataset.frames();
  for (size_t i = 0; i < frames.size(); ++i) {
    const DepthFrameView frame = feed.frame(i);
    const PipelineResult& r = pipeline.process(frame, feed.sonar_at(frame.stamp_ns));
    for (const CandidateRecord& c : r.candidates) {
      if (c.outcome != CandidateOutcome::kConfirmed || c.blob.area_px <= 0) continue;
      SpeckleObservation o;
      o.frame_index = frames[i].index;
      o.distance_m = speckle_distance_m(c.blob, frame.intrinsics);
      o.radius_px = speckle_radius_px(c.blob);
      o.sonar_range_m = r.sonar == SonarStatus::kUsed ? r.sonar_range_m : 0.0;
      out.push_back(o);
    }
    if (progress) progress(i + 1, frames.size());
  }
  return out;
}

RadiusLawFit fit_radius_law(const std::vector<SpeckleObservation>& observations, double fallback_exponent,
                            size_t min_observations, double min_span) {
  RadiusLawFit fit;
  fit.observations = observations.size();
  if (observations.size() < min_observations) {
    fit.message = "found " + std::to_string(observations.size()) + " confirmed speckles, need at least " +
                  std::to_string(min_observations) + " (fly or walk at the pane head-on, over a range of distances)";
    return fit;
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  fit.min_distance_m = observations.front().distance_m;
  fit.max_distance_m = fit.min_distance_m;
  for (const auto& o : observations) {
    const double x = std::log(o.distance_m), y = std::log(o.radius_px);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    fit.min_distance_m = std::min(fit.min_distance_m, o.distance_m);
    fit.max_distance_m = std::max(fit.max_distance_m, o.distance_m);
  }
  const double n = static_cast<double>(observations.size());
  double slope, intercept;
  if (fit.max_distance_m >= min_span * fit.min_distance_m) {
    slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    intercept = (sy - slope * sx) / n;
    fit.exponent_fitted = true;
  } else {
    slope = -fallback_exponent;
    intercept = (sy - slope * sx) / n;
    std::ostringstream why;
    why << "distances span only " << fit.min_distance_m << "-" << fit.max_distance_m
        << " m: exponent kept at " << fallback_exponent << ", constant fitted";
    fit.message = why.str();
  }
  double ss = 0;
  for (const auto& o : observations) {
    const double e = std::log(o.radius_px) - (intercept + slope * std::log(o.distance_m));
    ss += e * e;
  }
  fit.log_rms = std::sqrt(ss / n);
  fit.radius_at_1m_px = std::exp(intercept);
  fit.exponent = -slope;
  // Three sigma of the scatter, never tighter than one bank step (2^(1/3)).
  fit.tolerance = std::max(1.26, std::exp(3.0 * fit.log_rms));
  fit.ok = true;
  return fit;
}

}  // namespace glassfuse::tools
