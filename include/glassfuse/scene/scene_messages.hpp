#pragma once
// What glassfuse knows about a frame and a flight, as "scene channels" a ROS 2 tool or Foxglove
// draws: each message is a topic, a ROS 2 type (its ros2msg schema: scene_channel()) and its CDR
// bytes, ready for an MCAP file (export, record --mcap) or a Foxglove WebSocket channel (the bridge).
// No DDS: the types are written with Fast CDR alone, field for field as ROS 2 Humble defines them.
//
//   detections   glassfuse_msgs/msg/GlassDetections   the frame's detections (the node's own ROS 2 output type)
//   tf           tf2_msgs/msg/TFMessage               world -> camera frame, from the camera's pose
//   pane_map     visualization_msgs/msg/MarkerArray   DELETEALL, then per pane a translucent TRIANGLE_LIST
//                                                     polygon and a TEXT_VIEW_FACING label
//   sonar_cone   visualization_msgs/msg/Marker        the sonar's beam as a cone (Foxglove draws no Range)
//   diagnostics  diagnostic_msgs/msg/DiagnosticArray  health and loss counters
//   occupancy    visualization_msgs/msg/MarkerArray   DELETEALL, then a CUBE_LIST of the occupied voxels
//   octomap      octomap_msgs/msg/Octomap             the octree, binary (rviz2's octomap plugin)
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/map/pane_map.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/scene/scene_names.hpp"

namespace glassfuse::scene {

// A channel as MCAP and the Foxglove WebSocket protocol declare it.
struct SceneChannel {
  std::string topic;
  std::string schema_name;                // "tf2_msgs/msg/TFMessage" and the like
  std::string schema_encoding = "ros2msg";
  std::string schema_text;                // the ros2msg definition with its dependencies
  std::string message_encoding = "cdr";
};

struct SceneMessage {
  std::string topic;
  std::string schema_name;
  int64_t stamp_ns = 0;        // the data's own stamp (MCAP log and publish time on export)
  std::vector<uint8_t> cdr;    // little-endian CDR with its 4-byte encapsulation header
};

// The channel of `topic` carrying `schema_name`; std::invalid_argument for a type we do not define.
SceneChannel scene_channel(const std::string& topic, const std::string& schema_name);
SceneChannel channel_of(const SceneMessage& message);

// One detection, field for field as glassfuse_msgs/GlassDetection (ros2/glassfuse_msgs/msg).
struct SceneDetection {
  float u = 0, v = 0;          // speckle centre, pixels
  float depth = 0;             // m
  float normal[3] = {0, 0, 0}; // camera frame, unit, pointing at the camera; 0 0 0 = unknown
  float plane_offset = 0;      // m
  uint32_t track_id = 0, hits = 0;
  uint32_t x_offset = 0, y_offset = 0, width = 0, height = 0;  // box of the filled pixels
  uint32_t filled_pixels = 0;
  float circularity = 0, empty_ratio = 0;
  uint8_t source = 0;          // 0 = this frame's speckle, 1 = a pane of the map
};
SceneDetection detection_of(const GlassDetection& detection);

struct FrameDetections {
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  bool sonar_used = false;
  float sonar_range = 0;       // m; NaN when no reading was used
  uint32_t processing_us = 0;
  std::vector<SceneDetection> detections;
};

// A pane as drawn: its outline in the world frame and what its label says.
enum class PaneSource : uint8_t { kFlight, kPrior };
const char* pane_source_name(PaneSource source);  // "flight", "prior map"
struct ScenePane {
  uint32_t id = 0;
  std::vector<Eigen::Vector3d> outline;  // world, m, convex, in order
  uint32_t observations = 0;
  bool confirmed = true;                 // tentative panes are drawn fainter
  PaneSource source = PaneSource::kFlight;
};
ScenePane pane_of(const MapPane& pane);

// One entry of the diagnostics channel; `values` are key/value pairs as diagnostic_msgs/KeyValue.
enum class DiagnosticLevel : uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };
struct SceneDiagnostic {
  DiagnosticLevel level = DiagnosticLevel::kOk;
  std::string name, message, hardware_id;
  std::vector<std::pair<std::string, std::string>> values;
};

SceneMessage detections_message(const FrameDetections& frame, const SceneNames& names = {});
// The camera's pose (camera -> world) as the transform world -> names.camera_frame.
SceneMessage transform_message(const CameraPose& pose, const SceneNames& names = {});
SceneMessage pane_map_message(const std::vector<ScenePane>& panes, int64_t stamp_ns, const SceneNames& names = {});
// The beam as a cone of `field_of_view` (full angle, rad) along the camera's optical axis (z), as
// long as `range_m`; the pipeline treats the sonar as boresighted with the camera, so the cone is
// drawn in names.camera_frame. No echo (a range that is not finite, not positive or at least
// `max_range_m`) draws the cone to `max_range_m`, grey.
SceneMessage sonar_cone_message(int64_t stamp_ns, double range_m, double field_of_view, double max_range_m,
                                const SceneNames& names = {});
SceneMessage diagnostics_message(const std::vector<SceneDiagnostic>& statuses, int64_t stamp_ns,
                                 const SceneNames& names = {});
// Occupied voxel centres (world) as cubes of `resolution`; glass cells in the panes' colour.
struct SceneVoxel {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  bool glass = false;
};
SceneMessage occupancy_markers_message(const std::vector<SceneVoxel>& voxels, double resolution, int64_t stamp_ns,
                                       const SceneNames& names = {});
// `binary_data`: OcTree::writeBinaryData's bytes (OccupancyMap::binary_data()).
SceneMessage octomap_message(const std::string& binary_data, double resolution, int64_t stamp_ns,
                             const SceneNames& names = {});

}  // namespace glassfuse::scene
