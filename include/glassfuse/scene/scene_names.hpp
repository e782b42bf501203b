#pragma once
// The topic names and frame ids of the scene channels (scene_messages.hpp), in one place: export,
// record --mcap and the Foxglove bridge take them from here, and an import that kept a bag's own
// names (issue 29) fills them in instead of today's defaults.
#include <string>

namespace glassfuse::scene {

struct SceneNames {
  std::string detections = "/glassfuse/detections";  // glassfuse_msgs/GlassDetections
  std::string tf = "/tf";                              // tf2_msgs/TFMessage: world -> camera
  std::string pane_map = "/glassfuse/pane_map";        // visualization_msgs/MarkerArray
  std::string sonar_cone = "/sonar/cone";              // visualization_msgs/Marker
  std::string diagnostics = "/diagnostics";            // diagnostic_msgs/DiagnosticArray
  std::string occupancy = "/glassfuse/occupancy";      // visualization_msgs/MarkerArray (CUBE_LIST)
  std::string octomap = "/glassfuse/octomap";          // octomap_msgs/Octomap (binary)
  std::string world_frame = "world";                   // the poses' and the maps' frame (io::kMapFrameId)
  std::string camera_frame = "tof";                    // the depth camera: the transform's child frame
  std::string sonar_frame = "sonar";                   // the Range messages' frame
};

}  // namespace glassfuse::scene
