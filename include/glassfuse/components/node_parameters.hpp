#pragma once
// The node's whole parameter set: the pipeline's (parameter_table.hpp) plus the component's own
// (topic names, read-only after start; the diagnostics period). One table, one batch rule.
#include <string>
#include <vector>

#include "glassfuse/parameter_table.hpp"
#include "glassfuse/pipeline_parameters.hpp"

namespace glassfuse {

struct ComponentParameters {
  std::string depth_topic = "glassfuse/depth";
  std::string range_topic = "glassfuse/range";
  std::string fused_topic = "glassfuse/fused_depth";
  std::string diagnostics_topic = "glassfuse/diagnostics";
  std::string parameter_request_topic = "glassfuse/parameter_request";
  std::string parameter_reply_topic = "glassfuse/parameter_reply";
  std::string parameter_events_topic = "glassfuse/parameter_events";
  std::string pose_topic = "glassfuse/pose";  // PoseStamped input (odometry), for the pane map
  std::string map_topic = "glassfuse/map";    // GlassMap output
  std::string compressed_topic = "glassfuse/fused_depth/compressed";
  double diagnostics_period_s = 1.0;
  // Frames larger than this are refused ("too_large") before they are copied: a hostile or broken
  // sender cannot grow the node's memory (a single 8192x8192 32FC1 frame is 256 MiB). 2x VGA.
  int max_width = 1280;
  int max_height = 960;
  // The radio-link stream (docs/qos.md): every n-th fused frame, and a bandwidth cap (bytes/s,
  // 0 = none) enforced by a Fast DDS flow controller, fixed when the node starts.
  int64_t remote_every_nth = 1;
  int64_t remote_max_bytes_per_s = 0;
};

struct NodeParameters {
  PipelineParameters pipeline;
  ComponentParameters component;
};

// Pipeline descriptors followed by the component's, in a stable order.
const std::vector<ParameterDescriptor>& node_parameter_descriptors();
const ParameterDescriptor* find_node_parameter(const std::string& name);

// Throws ParameterError for an unknown name.
ParameterValue get_node_parameter(const NodeParameters& params, const std::string& name);

// Validates and applies a batch as a whole, as apply_parameters does; `base` never changes.
NodeParameters apply_node_parameters(const NodeParameters& base, const std::vector<ParameterAssignment>& batch,
                                     ReadOnly read_only = ReadOnly::kRefuse);

// ROS-style names: "drone1" + "glassfuse/depth" -> "drone1/glassfuse/depth" (slashes around either
// part are ignored; an empty namespace leaves the name as it is), and the node's "/drone1/glassfuse".
std::string namespaced_topic(const std::string& node_namespace, const std::string& name);
std::string fully_qualified_node_name(const std::string& node_namespace, const std::string& node_name);

// Names whose values differ between two sets, in descriptor order (for parameter events).
std::vector<std::string> changed_parameters(const NodeParameters& before, const NodeParameters& after);

}  // namespace glassfuse
