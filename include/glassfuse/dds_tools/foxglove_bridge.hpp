#pragma once
// The ground station's Foxglove bridge (docs/foxglove.md): subscribes to the node's DDS topics and
// republishes them on a Foxglove WebSocket server (src/foxglove) as channels Foxglove renders: the
// fused depth and the glass mask as sensor_msgs/Image (CDR), the camera pose, the node's
// diagnostics and the bridge's own loss counts (JSON); the `parameters` capability maps to the
// node's parameter service (ParameterClient) and its change events. Wiring only: every message
// is converted by the existing ROS 2 encoders.
#include <chrono>
#include <memory>
#include <string>

#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/dds_tools/seq_gap_counter.hpp"
#include "glassfuse/foxglove/server.hpp"
#include "glassfuse/ros/ros2_topics.hpp"
#include "glassfuse/scene/scene_names.hpp"

namespace glassfuse::dds {
class Participant;
}

namespace glassfuse::dds_tools {

struct FoxgloveBridgeOptions {
  bool raw = false;                  // the raw FusedDepth topic (best effort) instead of the compressed one
  ComponentParameters topics;        // the node's topic names (namespace applied by node_namespace)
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
  uint64_t poses_refused = 0;        // not finite or not a unit quaternion: no transform sent
  SeqGapTotals loss;                 // fused frames missing on the DDS side
  size_t undecodable = 0;            // compressed frames that did not decode
  foxglove::ServerTotals server;     // clients and their drops
};

class FoxgloveBridge {
 public:
  // Throws dds::DdsError (readers) or foxglove::ServerError (address in use).
  FoxgloveBridge(dds::Participant& participant, foxglove::ServerOptions server, const FoxgloveBridgeOptions& options);
  ~FoxgloveBridge();  // DDS readers first, then the server, then the parameter client

  uint16_t port() const;
  FoxgloveBridgeCounts counts() const;
  // Once a second from the owner's loop: the loss counts as a message on /glassfuse/bridge.
  void publish_status();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse::dds_tools
