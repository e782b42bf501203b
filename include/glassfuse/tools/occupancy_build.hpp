#pragma once
// The job behind `glassfuse map`: two occupancy maps of a flight, one from the raw depth (the
// baseline) and one from a result's fused depth and glass mask, in the poses' world frame; their
// scores against DIR/scene.yaml when the dataset has one; .bt files and figures (docs/mapping.md).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/occupancy/map_metric.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"
#include "glassfuse/tools/offline.hpp"

namespace glassfuse::tools {

struct OccupancyBuildOptions {
  occupancy::OccupancyParams params;
  double max_pose_age_s = 0.1;  // a frame whose nearest pose is older is skipped (counted)
  int figure_pixels_per_cell = 4;
};

struct OccupancyMaps {
  explicit OccupancyMaps(const occupancy::OccupancyParams& params) : baseline(params), fused(params) {}
  occupancy::OccupancyMap baseline, fused;
  size_t frames = 0;               // integrated into both
  size_t frames_without_pose = 0;  // skipped
  size_t frames_without_result = 0;  // skipped: the result has no row for them (a dropped frame)
  double median_integrate_us = 0;  // one frame into one map
  std::optional<occupancy::MapScore> baseline_score, fused_score;  // with scene.yaml
  std::vector<Eigen::Vector3d> trajectory;  // the camera's positions (poses.csv), drawn in the figures
};

// Throws io::DatasetError for a dataset without poses, a result of another size, unreadable files.
OccupancyMaps build_occupancy_maps(const io::Dataset& dataset, const std::string& result_dir,
                                   const OccupancyBuildOptions& options, const Progress& progress = {});

// OUT/baseline.bt, fused.bt, top.png, side.png and map_metrics.yaml (scores when known), each
// written atomically. `out_dir` must exist.
void write_occupancy_outputs(const OccupancyMaps& maps, const std::string& out_dir, const OccupancyBuildOptions& options);

}  // namespace glassfuse::tools
