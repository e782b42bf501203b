#pragma once
// The node's DDS messages as the scene channels' input (src/scene): what record --mcap and the
// Foxglove bridge draw from a FusedDepth's detections and a GlassMap's panes.
#include <string>
#include <vector>

#include "Diagnostics.h"
#include "FusedDepth.h"
#include "GlassMap.h"
#include "glassfuse/scene/scene_messages.hpp"

namespace glassfuse::dds_tools {

// Stamp, seq, sonar and timing of the frame with every detection, field for field.
scene::FrameDetections scene_detections(const msg::FusedDepth& fused);
// Every pane of the map with its outline (tentative ones flagged; GlassMap names no prior panes).
std::vector<scene::ScenePane> scene_panes(const msg::GlassMap& map);

// A node's (or the mapper's) Diagnostics as one diagnostic_msgs status named after the node: WARN
// when it dropped or refused anything or missed deadlines so far, else OK; every counter a key/value
// ("frames_in", "dropped.queue_full", "link.depth.sample_lost", "processing_p99_ms", ...).
std::vector<scene::SceneDiagnostic> scene_diagnostics(const msg::Diagnostics& diagnostics);

// OctoMap binary data (the mapper's OctomapBinary, a .bt file's body) as the occupancy markers'
// voxels: its occupied cells at the finest resolution. std::invalid_argument if it does not read.
std::vector<scene::SceneVoxel> scene_voxels(const std::string& binary_data, double resolution);

}  // namespace glassfuse::dds_tools
