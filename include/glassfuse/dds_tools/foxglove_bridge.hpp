#pragma once
// The ground station's Foxglove bridge (docs/foxglove.md): subscribes to the node's DDS topics and
// republishes them on a Foxglove WebSocket server (src/foxglove) as channels Foxglove renders: the
// fused depth and the glass mask as sensor_msgs/Image (CDR), the camera pose, the node's
// diagnostics and the bridge's own loss counts (JSON), each frame's node-publish and bridge times
// (JSON), the scene channels and, while a mapper runs, its occupancy; the `parameters` capability maps to the
// node's parameter service (ParameterClient) and its change events. Wiring only: every message
// is converted by the existing ROS 2 encoders.
// Built on the process skeleton (components/process_skeleton.hpp): its participant is a
// ProcessParticipant; the DDS listeners only hand samples to a ProcessWorker, whose thread decodes
// the compressed frames, encodes every channel and, once a second, publishes the bridge's status.
#include <chrono>
#include <memory>
#include <string>

#include "glassfuse/components/mapper_parameters.hpp"
#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/dds/transport_options.hpp"
#include "glassfuse/dds_tools/seq_gap_counter.hpp"
#include "glassfuse/foxglove/server.hpp"
#include "glassfuse/ros/ros2_topics.hpp"
#include "glassfuse/scene/scene_names.hpp"

namespace glassfuse::dds {
class Participant;
}

namespace glassfuse::dds_tools {

struct FoxgloveBridgeOptions {
  dds::Participant* participant = nullptr;  // the caller's (not owned); null: an own one from `transport`
  dds::TransportOptions transport;
  bool raw = false;                  // the raw FusedDepth topic (best effort) instead of the compressed one
  ComponentParameters topics;        // the node's topic names (namespace applied by node_namespace)
  std::string octomap_topic = MapperParameters{}.octomap_topic;  // the mapper's OctomapBinary
  std::string node_namespace;
  std::string node = "/glassfuse";   // the parameter service's node
  std::chrono::milliseconds parameter_timeout{3000};
  ros::Ros2Topics channels;          // the channels' topic names and frame ids (as `export` writes them)
  scene::SceneNames scene;           // the scene channels' (detections, /tf, pane map, sonar cone, diagnostics)
  double sonar_field_of_view = 0.35;  // rad, the drawn cone's full angle (io::DatasetInfo's default)
  double sonar_max_range = 6.45;     // m, the cone's length when no reading was used (SonarReading's default)
};

struct FoxgloveBridgeCounts {
  uint64_t frames = 0;               // fused frames received from DDS
  uint64_t poses = 0, maps = 0, diagnostics = 0;
  uint64_t octomaps = 0;             // the mapper's occupancy maps received
  uint64_t octomaps_refused = 0;     // not readable as an octree: not sent
  uint64_t poses_refused = 0;        // not finite or not a unit quaternion: no transform sent
  uint64_t superseded = 0;           // fused frames replaced by a newer one before the worker took them
  uint64_t queue_dropped = 0;        // poses, maps, diagnostics, parameter events dropped: the worker's
                                     // queue (kFoxgloveBridgeQueue) was full
  SeqGapTotals loss;                 // fused frames missing on the DDS side
  size_t undecodable = 0;            // compressed frames that did not decode
  foxglove::ServerTotals server;     // clients and their drops
};

// The samples (other than frames, newest wins) waiting for the worker at most: more than ten
// seconds of poses, maps and diagnostics at 10 Hz, so only a worker stalled that long drops one.
constexpr size_t kFoxgloveBridgeQueue = 256;

class FoxgloveBridge {
 public:
  // Throws dds::DdsError (participant, readers) or foxglove::ServerError (address in use).
  FoxgloveBridge(foxglove::ServerOptions server, const FoxgloveBridgeOptions& options);
  ~FoxgloveBridge();  // DDS readers first, then the worker, then the server, then the parameter client

  uint16_t port() const;
  FoxgloveBridgeCounts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse::dds_tools
