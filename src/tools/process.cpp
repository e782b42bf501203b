#include <filesystem>

#include "glassfuse/io/dataset_id.hpp"
#include "glassfuse/io/map_file.hpp"
#include "glassfuse/map/map_stage.hpp"
#include "glassfuse/median.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/tools/dataset_feed.hpp"
#include "glassfuse/tools/offline.hpp"

namespace glassfuse::tools {

ProcessSummary process_dataset(const io::Dataset& dataset, const std::string& out_dir, const PipelineParameters& params,
                               const Progress& progress, const FrameObserver& observe) {
  Pipeline pipeline(params);
  // An observer reads the candidates (process --explain): their blobs measured in full.
  pipeline.set_measure_refused_blobs(static_cast<bool>(observe));
  MapStage map(params.map);
  // The prior is read before the output folder exists: a bad file leaves nothing behind.
  if (!params.map.prior_file.empty()) {
    map.load_prior(io::read_prior_panes(params.map.prior_file));
  }
  const bool save_map = params.map.enabled && !dataset.poses().empty();
  PoseHistory poses;
  size_t next_pose = 0;
  std::vector<double> map_us;
  cv::Mat source;
  // A source column only when the map can fill: poses and the map on.
  io::ResultWriter writer(out_dir, {}, save_map);
  io::write_dataset_id(out_dir, io::dataset_id(dataset));  // eval, export and map check it
  DatasetFeed feed(dataset);
  ProcessSummary summary;
  std::vector<double> processing;
  const auto& frames = dataset.frames();
  for (size_t i = 0; i < frames.size(); ++i) {
    const DepthFrameView frame = feed.frame(i);
    // Poses as sonar: what odometry said up to this stamp has arrived (the node's rule too).
    while (next_pose < dataset.poses().size() && dataset.poses()[next_pose].stamp_ns <= frames[i].stamp_ns) {
      poses.push(dataset.poses()[next_pose++]);
    }
    const PipelineResult& speckle = pipeline.process(frame, feed.sonar_at(frame.stamp_ns));
    const auto pose = poses.at(frame.stamp_ns, static_cast<int64_t>(params.map.max_pose_age_s * 1e9));
    const PipelineResult& result = map.apply(speckle, pipeline.filtered_metres(), frame.intrinsics, frame.stamp_ns, pose,
                                             pipeline.unfiltered_metres());
    const bool mapped = map.last_frame().status == MapFrameStatus::kUsed;
    if (mapped) {
      // Which fill each glass pixel came from, for the figures: 1 speckle, 2 map.
      source.create(result.mask.size(), CV_8UC1);
      source.setTo(0);
      source.setTo(2, result.mask);
      source.setTo(1, speckle.mask);
      source.setTo(0, result.mask == 0);  // a detection the map took back is no fill at all
      summary.frames_with_pose += 1;
      summary.frames_map_filled += map.last_frame().filled_pixels > 0 ? 1 : 0;
      summary.openings_heard_through += static_cast<uint64_t>(map.last_frame().openings_heard_through);
      summary.panes_heard_past += static_cast<uint64_t>(map.last_frame().panes_heard_past);
      summary.detections_retracted += static_cast<uint64_t>(map.last_frame().detections_retracted);
      map_us.push_back(map.last_frame().elapsed_us);
    }
    cv::Mat fused_png = result.fused;
    if (fused_png.type() != CV_16UC1) {
      // Results are stored in the dataset's own units.
      result.fused.convertTo(fused_png, CV_16UC1, 1.0 / dataset.info().depth_scale);
    }
    writer.add(frames[i].index, frames[i].stamp_ns, fused_png, result.mask, static_cast<int>(result.detections.size()),
               static_cast<uint32_t>(result.timings.total_us + map.last_frame().elapsed_us),
               {}, mapped ? source : cv::Mat());
    summary.frames += 1;
    summary.frames_with_detections += result.detections.empty() ? 0 : 1;
    summary.sonar_used += result.sonar == SonarStatus::kUsed ? 1 : 0;
    processing.push_back(result.timings.total_us + map.last_frame().elapsed_us);
    if (observe) observe(frames[i], result);
    if (progress) progress(i + 1, frames.size());
  }
  writer.close();
  // The map after the last frame, for a later flight's map.prior_file (the format record writes).
  if (save_map) {
    const int64_t last_stamp = frames.empty() ? 0 : frames.back().stamp_ns;
    io::write_map_file((std::filesystem::path(out_dir) / "map.yaml").string(), io::map_file_of(map.map(), last_stamp));
  }
  if (!processing.empty()) {
    summary.median_processing_us = median_in_place(processing);
  }
  if (!map_us.empty()) {
    summary.median_map_us = median_in_place(map_us);
  }
  summary.panes_confirmed = map.map().confirmed_count();
  summary.opening_observations = map.map().counters().opening_observations;
  summary.panes_refuted = map.map().counters().refuted_parallax;
  summary.prior_panes_loaded = map.map().counters().prior_loaded;
  summary.prior_panes_dropped = map.map().counters().prior_dropped;
  return summary;
}

}  // namespace glassfuse::tools
