#pragma once
// MapperComponent (`glassfuse mapper`): live occupancy mapping. Subscribes FusedDepth and the pose,
// integrates each frame with the pose at its stamp into an OctoMap octree on its own thread (newest
// frame wins; DDS callbacks only copy and count), publishes the octree as OctomapBinary (reliable,
// transient-local: a late viewer gets the last map), writes it as .bt on mapper.save and on request,
// and serves parameters and Diagnostics as the node does. The octree is glassfuse_occupancy's.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "glassfuse/components/glass_fusion_component.hpp"
#include "glassfuse/components/mapper_parameters.hpp"
#include "glassfuse/components/mapper_ros2_wire.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"

namespace glassfuse {

struct MapperOptions {
  dds::TransportOptions transport;          // used when `participant` is null
  dds::Participant* participant = nullptr;  // share a participant (in-process composition); not owned
  std::string node_name = "glassfuse_mapper";
  std::string node_namespace;
  std::string parameter_file;               // ROS 2 layout under `<node_name>:` or `/**:`; empty = defaults
  std::vector<ParameterAssignment> overrides;  // after the file; read-only ones allowed here
  // The ROS 2 wire (docs/mapping.md): set, the pose comes from geometry_msgs/PoseStamped on ROS 2's
  // topic instead of glassfuse's, and the octree also goes out as octomap_msgs/Octomap; FusedDepth,
  // OctomapBinary, parameters and diagnostics stay on glassfuse's topics.
  std::optional<MapperRos2Topics> ros2;
};

struct MapperDiagnostics {
  uint64_t frames_in = 0;          // FusedDepth received
  uint64_t frames_integrated = 0;
  Counters dropped;                // "superseded" (a newer frame came while integrating), "no_pose", "undecodable"
  Counters rejected;               // pose messages refused: "pose_not_finite", "quaternion_not_unit"
  double integrate_p50_ms = 0, integrate_p99_ms = 0;
  uint64_t occupied_cells = 0;     // finest-resolution occupied cells, at the last integration
  uint64_t publications = 0;       // OctomapBinary written
  uint64_t ros2_publications = 0;  // octomap_msgs/Octomap written (--ros2)
  uint64_t saves = 0;              // .bt files written
  int octomap_readers = 0;         // matched now
  int ros2_octomap_readers = 0;    // matched now (--ros2)
};

class MapperComponent {
 public:
  // Throws io::ParameterFileError, ParameterError or dds::DdsError; nothing runs if it throws.
  explicit MapperComponent(const MapperOptions& options);
  ~MapperComponent();  // stops the worker, then the DDS entities
  MapperComponent(const MapperComponent&) = delete;
  MapperComponent& operator=(const MapperComponent&) = delete;

  const std::string& fully_qualified_name() const { return fqn_; }
  std::string topic(const std::string& name) const;

  MapperParameters parameters() const;
  MapperDiagnostics diagnostics() const;

  // The octree as it is now (between two integrations).
  std::vector<occupancy::OccupiedCell> occupied_cells() const;
  std::string binary_data() const;
  // Writes the octree as .bt to `path` atomically; returns the bytes written. Throws io errors.
  size_t save(const std::string& path);

  bool wait_for_peers(int fused_writers, int octomap_readers, int timeout_ms) const;
  // --ros2: the ROS 2 pose writers and Octomap readers; false without --ros2.
  bool wait_for_ros2_peers(int pose_writers, int octomap_readers, int timeout_ms) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string fqn_;
};

}  // namespace glassfuse
