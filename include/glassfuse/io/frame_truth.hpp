#pragma once
// DIR/truth.csv (docs/dataset.md): the simulator's per-frame truth beyond the masks (the pane in
// view, its distance and angle, the speckle drawn), which eval uses to score by distance and angle.
#include <string>
#include <vector>

#include "glassfuse/sim/frame_truth.hpp"

namespace glassfuse::io {

void write_frame_truth(const std::string& dataset_dir, const std::vector<sim::FrameTruth>& rows);

// Empty when the dataset has no truth.csv (a real recording); a malformed file is a DatasetError
// naming the line.
std::vector<sim::FrameTruth> read_frame_truth(const std::string& dataset_dir);

}  // namespace glassfuse::io
