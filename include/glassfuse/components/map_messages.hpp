#pragma once
// PoseStamped and GlassMap messages <-> the map library's types.
#include <optional>
#include <string>

#include "GlassMap.h"
#include "PoseStamped.h"
#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/map/pane_map.hpp"

namespace glassfuse::map_messages {

// A pose, or why it cannot be used: "pose_not_finite", "quaternion_not_unit" (more than 1 % off).
struct PoseCheck {
  std::optional<CameraPose> pose;
  const char* reason = nullptr;
};
PoseCheck read_pose(const msg::PoseStamped& message);

void fill_pose(const CameraPose& pose, const std::string& frame_id, uint64_t seq, msg::PoseStamped& out);

// Every pane of `map` (tentative ones flagged), stamped `stamp_ns`.
void fill_glass_map(const PaneMap& map, int64_t stamp_ns, uint64_t seq, msg::GlassMap& out);

}  // namespace glassfuse::map_messages
