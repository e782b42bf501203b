#pragma once
// GlassFusionComponent: the onboard node. Subscribes DepthFrame and Range, runs the pipeline on its
// own worker thread (newest frame wins), publishes FusedDepth, Diagnostics and parameter events,
// and serves parameter requests. It wires DDS to the pipeline; the algorithm stays in the library.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/components/ros2_wire.hpp"
#include "glassfuse/dds/transport_options.hpp"
#include "glassfuse/parameter_table.hpp"
#include "glassfuse/ros/ros2_topics.hpp"

namespace glassfuse {

namespace dds {
class Participant;
}

// As rclcpp::NodeOptions: where to attach, what to call the node, where its parameters come from.
struct GlassFusionOptions {
  dds::TransportOptions transport;          // used when `participant` is null
  dds::Participant* participant = nullptr;  // share a participant (in-process composition); not owned
  std::string node_name = "glassfuse";
  std::string node_namespace;               // prefixes every topic, e.g. "drone1" -> "drone1/glassfuse/depth"
  std::string parameter_file;               // ROS 2 layout under `<node_name>:` or `/**:`; empty = defaults
  std::vector<ParameterAssignment> overrides;  // after the file; read-only ones allowed here
  // OpenCV's worker threads for this process (cv::setNumThreads); < 0 leaves OpenCV's default. One:
  // at VGA its parallel_for saves less than its spinning workers burn (docs/performance.md).
  int opencv_threads = 1;
  // Publish from a thread of its own (one-slot, newest wins), so the pipeline never waits on the
  // network. Off: the worker writes itself, as before; kept to measure the two (docs/qos.md).
  bool publisher_thread = true;
  // The ROS 2 wire (docs/ros2.md): set, the inputs are ROS 2's sensor topics instead of glassfuse's
  // (never both, so a frame is never taken twice) and the output also goes out as ROS 2 images and
  // glassfuse_msgs/GlassDetections; parameters, diagnostics, the compressed stream and the map stay
  // on glassfuse's topics, for its own tools.
  std::optional<ros::Ros2Topics> ros2;
  // The ROS 2 wire: how long a depth image waits for its amplitude image (docs/ros2.md).
  std::chrono::nanoseconds ros2_amplitude_wait = kAmplitudeWait;
};

using Counters = std::map<std::string, uint64_t>;

// The numbers the Diagnostics topic carries.
struct DiagnosticsSnapshot {
  uint64_t frames_in = 0;    // DepthFrames received
  uint64_t frames_out = 0;   // FusedDepth published
  Counters dropped;          // frames never processed: "superseded" (newest frame won), "lost_in_transport";
                             // processed, not sent: "publish_superseded" (the publisher was busy), "write_failed"
  Counters rejected;         // malformed messages: "size_mismatch", "unsupported_encoding", "range_not_finite", ...
  Counters conditions;       // processed frames: "sonar_used", "sonar_missing", "sonar_stale", ...
  double sonar_age_s = -1;   // last frame stamp minus newest sonar stamp; < 0 if none yet
  uint64_t deadline_misses = 0;
  double processing_p50_ms = 0, processing_p99_ms = 0;
  uint64_t remote_out = 0;     // CompressedFusedDepth published
  uint64_t remote_bytes = 0;   // their compressed depth + mask bytes
  Counters readers;            // the node's own readers as Fast DDS reports them: "depth.sample_lost", ...
  int fused_readers = 0, remote_readers = 0;  // matched now
};

class GlassFusionComponent {
 public:
  // Throws io::ParameterFileError, ParameterError or dds::DdsError; nothing runs if it throws.
  explicit GlassFusionComponent(const GlassFusionOptions& options);
  ~GlassFusionComponent();  // stops the worker, then the DDS entities
  GlassFusionComponent(const GlassFusionComponent&) = delete;
  GlassFusionComponent& operator=(const GlassFusionComponent&) = delete;

  // "/glassfuse", "/drone1/glassfuse": what parameter requests address.
  const std::string& fully_qualified_name() const { return fqn_; }
  std::string topic(const std::string& name) const;  // with the namespace applied

  NodeParameters parameters() const;
  DiagnosticsSnapshot diagnostics() const;

  // True once the depth input and the fused output each have at least one match.
  bool wait_for_peers(int depth_writers, int fused_readers, int timeout_ms) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string fqn_;
};

}  // namespace glassfuse
