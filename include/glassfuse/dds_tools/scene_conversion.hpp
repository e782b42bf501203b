#pragma once
// The node's DDS messages as the scene channels' input (src/scene): what record --mcap and the
// Foxglove bridge draw from a FusedDepth's detections and a GlassMap's panes.
#include <vector>

#include "FusedDepth.h"
#include "GlassMap.h"
#include "glassfuse/scene/scene_messages.hpp"

namespace glassfuse::dds_tools {

// Stamp, seq, sonar and timing of the frame with every detection, field for field.
scene::FrameDetections scene_detections(const msg::FusedDepth& fused);
// Every pane of the map with its outline (tentative ones flagged; GlassMap names no prior panes).
std::vector<scene::ScenePane> scene_panes(const msg::GlassMap& map);

}  // namespace glassfuse::dds_tools
