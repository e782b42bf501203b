#pragma once
// The mapper's parameter set (glassfuse mapper, docs/mapping.md "Live mapping"): the octree's
// (fixed at start: it is the tree's resolution and sensor model), the publication and pose
// matching, the save trigger, the camera model the FusedDepth does not carry, and its topics.
#include <string>
#include <vector>

#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/depth_image.hpp"
#include "glassfuse/occupancy/occupancy_parameters.hpp"
#include "glassfuse/parameter_table.hpp"

namespace glassfuse {

struct MapperParameters {
  occupancy::OccupancyParams occupancy;  // resolution_m, max_range_m, stride: read-only
  double publish_period_s = 1.0;         // OctomapBinary at most this often, when the map changed
  double max_pose_age_s = 0.1;           // a frame without a pose this close to its stamp is skipped
  bool save = false;                     // trigger: writes save_path, then reads false again
  std::string save_path;                 // .bt file; empty = no save
  std::string frame_id = "world";        // the poses' world frame, in the OctomapBinary header
  // FusedDepth carries no intrinsics: the ToF's (PMD Flexx2 VGA, 56 x 44 deg, the simulator's).
  CameraIntrinsics camera{601.8, 594.0, 319.5, 239.5};
  std::string fused_topic = "glassfuse/fused_depth";
  std::string pose_topic = "glassfuse/pose";
  std::string octomap_topic = "glassfuse/octomap";
  std::string diagnostics_topic = "glassfuse/diagnostics";
  std::string parameter_request_topic = "glassfuse/parameter_request";
  std::string parameter_reply_topic = "glassfuse/parameter_reply";
  std::string parameter_events_topic = "glassfuse/parameter_events";
  double diagnostics_period_s = 1.0;
};

const std::vector<ParameterDescriptor>& mapper_parameter_descriptors();

// Throws ParameterError for an unknown name.
ParameterValue get_mapper_parameter(const MapperParameters& params, const std::string& name);

// Validates and applies a batch as a whole (ranges, then the occupancy rules); `base` never changes.
MapperParameters apply_mapper_parameters(const MapperParameters& base, const std::vector<ParameterAssignment>& batch,
                                         ReadOnly read_only = ReadOnly::kRefuse);

std::vector<std::string> changed_mapper_parameters(const MapperParameters& before, const MapperParameters& after);

}  // namespace glassfuse
