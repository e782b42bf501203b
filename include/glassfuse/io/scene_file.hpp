#pragma once
// DIR/scene.yaml: the scene's surfaces in the world frame, as the simulator drew them (walls split
// around their openings, frames as bars), for scoring a map against the truth (docs/mapping.md).
#include <string>
#include <vector>

#include "glassfuse/sim/scenario.hpp"

namespace glassfuse::io {

// `format: glassfuse-scene`, `version: 1`, `objects:` with kind, material, centre, size, yaw_deg,
// pitch_deg, name. Written atomically; throws DatasetError.
void write_scene(const std::string& path, const std::vector<sim::SceneObject>& objects);
// Throws DatasetError naming the file and line for a malformed file.
std::vector<sim::SceneObject> read_scene(const std::string& path);

}  // namespace glassfuse::io
