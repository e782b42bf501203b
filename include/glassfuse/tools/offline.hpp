#pragma once
// The offline jobs behind `glassfuse simulate`, `process` and `eval`: plain functions over folders,
// shared by the CLI, the demo and the tests.
#include <functional>
#include <string>
#include <vector>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/pipeline_parameters.hpp"
#include "glassfuse/sim/scenario.hpp"

namespace glassfuse {
struct PipelineResult;
}

namespace glassfuse::tools {

using Progress = std::function<void(size_t done, size_t total)>;

// Renders every frame and the sonar of `scenario` into a dataset folder. Returns the frame count.
size_t simulate_to_dataset(const sim::Scenario& scenario, const std::string& out_dir, const Progress& progress = {});

struct ProcessSummary {
  size_t frames = 0;
  size_t frames_with_detections = 0;
  size_t sonar_used = 0;
  double median_processing_us = 0;  // pipeline plus map stage
  size_t frames_with_pose = 0;      // frames the map stage ran on (map enabled, a pose in time)
  size_t frames_map_filled = 0;     // ...of which the map added glass to
  double median_map_us = 0;         // the map stage alone, over frames_with_pose
  size_t panes_confirmed = 0;       // in the map after the last frame
  uint64_t opening_observations = 0;  // map observations that were openings in a known wall (docs/map.md)
  uint64_t openings_heard_through = 0;  // enclosed openings left unfilled: the sonar heard beyond them
  uint64_t panes_heard_past = 0;        // frames x confirmed panes not drawn: the sonar heard beyond them
  uint64_t panes_refuted = 0;           // found diffuse by the parallax test (docs/map.md)
  uint64_t detections_retracted = 0;    // speckle detections of a refuted pane's thing, taken back
  size_t prior_panes_loaded = 0;    // from map.prior_file
  size_t prior_panes_dropped = 0;   // ...of which contradicted and dropped during the flight
};

// Runs the pipeline over a dataset as the node would (each frame with the newest sonar reading at
// or before its stamp; with poses.csv and map.enabled, the map stage after it, fed the poses up to
// the frame's stamp) and writes a result folder; with poses and the map on, also the final map as
// RESULT/map.yaml. With map.prior_file set the map starts from that file's confirmed panes (a bad
// file throws io::DatasetError before anything is written).
// `observe`, if set, sees each frame's result (e.g. to explain candidates).
using FrameObserver = std::function<void(const io::DatasetFrame&, const PipelineResult&)>;
ProcessSummary process_dataset(const io::Dataset& dataset, const std::string& out_dir, const PipelineParameters& params,
                               const Progress& progress = {}, const FrameObserver& observe = {});

}  // namespace glassfuse::tools
