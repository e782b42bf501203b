#include <algorithm>

#include "glassfuse/pipeline.hpp"
#include "glassfuse/sonar_history.hpp"
#include "glassfuse/tools/offline.hpp"

namespace glassfuse::tools {

ProcessSummary process_dataset(const io::Dataset& dataset, const std::string& out_dir, const PipelineParameters& params,
                               const Progress& progress, const FrameObserver& observe) {
  Pipeline pipeline(params);
  io::ResultWriter writer(out_dir);
  SonarHistory history;
  ProcessSummary summary;
  std::vector<double> processing;
  size_t next_sonar = 0;
  const auto& sonar = dataset.sonar();
  const auto& frames = dataset.frames();
  for (size_t i = 0; i < frames.size(); ++i) {
    // Everything the sonar said up to this frame's stamp has "arrived".
    while (next_sonar < sonar.size() && sonar[next_sonar].stamp_ns <= frames[i].stamp_ns) {
      history.push(dataset.sonar_reading(sonar[next_sonar++]));
    }
    DepthFrameView frame;
    frame.depth = dataset.load_depth(i);
    frame.intrinsics = dataset.info().intrinsics;
    frame.stamp_ns = frames[i].stamp_ns;
    const PipelineResult& result = pipeline.process(frame, history.at_or_before(frame.stamp_ns));
    cv::Mat fused_png = result.fused;
    if (fused_png.type() != CV_16UC1) {
      // Results are stored in the dataset's own units.
      result.fused.convertTo(fused_png, CV_16UC1, 1.0 / dataset.info().depth_scale);
    }
    writer.add(frames[i].index, frames[i].stamp_ns, fused_png, result.mask, static_cast<int>(result.detections.size()),
               static_cast<uint32_t>(result.timings.total_us));
    summary.frames += 1;
    summary.frames_with_detections += result.detections.empty() ? 0 : 1;
    summary.sonar_used += result.sonar == SonarStatus::kUsed ? 1 : 0;
    processing.push_back(result.timings.total_us);
    if (observe) observe(frames[i], result);
    if (progress) progress(i + 1, frames.size());
  }
  writer.close();
  if (!processing.empty()) {
    std::nth_element(processing.begin(), processing.begin() + static_cast<long>(processing.size() / 2), processing.end());
    summary.median_processing_us = processing[processing.size() / 2];
  }
  return summary;
}

}  // namespace glassfuse::tools
