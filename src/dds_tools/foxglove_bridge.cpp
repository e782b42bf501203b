#include "glassfuse/dds_tools/foxglove_bridge.hpp"

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>

#include "DiagnosticsPubSubTypes.h"
#include "GlassMapPubSubTypes.h"
#include "OctomapBinaryPubSubTypes.h"
#include "ParameterPubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "glassfuse/components/compressed_conversion.hpp"
#include "glassfuse/components/map_messages.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/parameter_client.hpp"
#include "glassfuse/components/parameter_messages.hpp"
#include "glassfuse/components/process_skeleton.hpp"
#include "glassfuse/dds/error.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds_tools/fused_subscription.hpp"
#include "glassfuse/dds_tools/scene_conversion.hpp"
#include "glassfuse/ros/glassfuse_messages.hpp"
#include "glassfuse/ros/ros2_definitions.hpp"

namespace glassfuse::dds_tools {

namespace {

using nlohmann::json;

foxglove::Channel bridge_cdr_channel(const std::string& topic, const std::string& type) {
  return {topic, "cdr", type, ros::ros2msg_definition(type), "ros2msg"};
}

foxglove::Channel bridge_scene_channel(const std::string& topic, const std::string& type) {
  const scene::SceneChannel c = scene::scene_channel(topic, type);
  return {c.topic, c.message_encoding, c.schema_name, c.schema_text, c.schema_encoding};
}

std::vector<std::pair<std::string, std::string>> bridge_key_values(const std::vector<msg::Counter>& counters,
                                                                   const std::string& prefix) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& c : counters) out.emplace_back(prefix + c.reason(), std::to_string(c.count()));
  return out;
}

// JSON channels: what has no ROS 2 type of ours (diagnostics, the pane map, the bridge's counts);
// Foxglove shows them in Raw Messages and plots their fields.
foxglove::Channel bridge_json_channel(const std::string& topic, const std::string& name, const json& properties) {
  const json schema = {{"title", name}, {"type", "object"}, {"properties", properties}};
  return {topic, "json", name, schema.dump(), "jsonschema"};
}

json bridge_counters(const std::vector<msg::Counter>& counters) {
  json out = json::object();
  for (const auto& c : counters) out[c.reason()] = c.count();
  return out;
}

// NaN is not JSON: null instead.
json bridge_number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

foxglove::ParameterValue bridge_value(const ParameterValue& v) {
  return std::visit([](const auto& x) -> foxglove::ParameterValue { return x; }, v);
}

}  // namespace

// Named, not anonymous: they are members' types of FoxgloveBridge::Impl, which has linkage (GCC's
// -Wsubobject-linkage refuses the anonymous ones when a unity build joins this file with others).
namespace foxglove_bridge_detail {

// One fused frame as DDS delivered it: compressed (decoded on the worker) or raw.
struct BridgeFrame {
  bool compressed = false;
  int64_t published_ns = 0;  // the node's DataWriter's source_timestamp (0: not known)
  int64_t received_ns = 0;   // the bridge's listener had it (wall clock)
  msg::CompressedFusedDepth packed;
  msg::FusedDepth fused;
};

// One sample for the worker, in arrival order. A kFrame only says a frame waits in the frames'
// hand-off (newest wins); the others carry their sample, which is never superseded.
struct BridgeInput {
  enum class Kind { kNone, kFrame, kPose, kMap, kDiagnostics, kEvent, kOctomap } kind = Kind::kNone;
  msg::PoseStamped pose;
  msg::GlassMap map;
  msg::OctomapBinary octomap;
  msg::Diagnostics diagnostics;
  msg::ParameterEvent event;
};

}  // namespace foxglove_bridge_detail

struct FoxgloveBridge::Impl {
  using BridgeFrame = foxglove_bridge_detail::BridgeFrame;
  using BridgeInput = foxglove_bridge_detail::BridgeInput;
  using PoseReader = dds::Reader<msg::PoseStamped, msg::PoseStampedPubSubType>;
  using MapReader = dds::Reader<msg::GlassMap, msg::GlassMapPubSubType>;
  using DiagnosticsReader = dds::Reader<msg::Diagnostics, msg::DiagnosticsPubSubType>;
  using EventReader = dds::Reader<msg::ParameterEvent, msg::ParameterEventPubSubType>;
  using OctomapReader = dds::Reader<msg::OctomapBinary, msg::OctomapBinaryPubSubType>;

  Impl(foxglove::ServerOptions server_options, const FoxgloveBridgeOptions& o)
      : options(o),
        node(fully_qualified_node_name("", o.node)),
        process_participant(o.participant, o.transport) {
    dds::Participant& participant = *process_participant;
    // Under DDS-Security a `ground` enclave is not granted the parameter service nor the node's
    // inputs (docs/security.md): the bridge then serves without them and says so, once.
    try {
      parameters = std::make_unique<ParameterClient>(participant, o.node, o.topics, o.node_namespace);
      server_options.parameters.get = [this](const std::vector<std::string>& names) { return get(names); };
      server_options.parameters.set = [this](const std::vector<foxglove::Parameter>& batch) { return set(batch); };
      server_options.parameters_subscribe = true;
    } catch (const dds::DdsError& e) {
      std::fprintf(stderr, "foxglove: no parameters capability (%s)\n", e.what());
    }
    server = std::make_unique<foxglove::Server>(std::move(server_options));
    const auto& c = options.channels;
    fused_channel = server->add_channel(bridge_cdr_channel(c.fused, "sensor_msgs/msg/Image"));
    mask_channel = server->add_channel(bridge_cdr_channel(c.mask, "sensor_msgs/msg/Image"));
    pose_channel = server->add_channel(bridge_cdr_channel(c.pose, "geometry_msgs/msg/PoseStamped"));
    const scene::SceneNames& n = options.scene;
    detections_channel = server->add_channel(bridge_scene_channel(n.detections, "glassfuse_msgs/msg/GlassDetections"));
    tf_channel = server->add_channel(bridge_scene_channel(n.tf, "tf2_msgs/msg/TFMessage"));
    pane_markers_channel = server->add_channel(bridge_scene_channel(n.pane_map, "visualization_msgs/msg/MarkerArray"));
    sonar_channel = server->add_channel(bridge_scene_channel(n.sonar_cone, "visualization_msgs/msg/Marker"));
    diagnostic_array_channel = server->add_channel(bridge_scene_channel(n.diagnostics, "diagnostic_msgs/msg/DiagnosticArray"));
    map_channel = server->add_channel(bridge_json_channel(
        "/glassfuse/pane_map/json", "glassfuse.GlassMap",
        {{"seq", {{"type", "integer"}}}, {"revision", {{"type", "integer"}}}, {"panes", {{"type", "array"}}}}));
    diagnostics_channel = server->add_channel(bridge_json_channel(
        "/glassfuse/diagnostics", "glassfuse.Diagnostics",
        {{"node", {{"type", "string"}}}, {"frames_in", {{"type", "integer"}}}, {"frames_out", {{"type", "integer"}}},
         {"dropped", {{"type", "object"}}}, {"rejected", {{"type", "object"}}}, {"conditions", {{"type", "object"}}},
         {"link", {{"type", "object"}}}, {"processing_p99_ms", {{"type", "number"}}}}));
    status_channel = server->add_channel(bridge_json_channel(
        "/glassfuse/bridge", "glassfuse.BridgeStatus",
        {{"frames", {{"type", "integer"}}}, {"missing", {{"type", "integer"}}}, {"late", {{"type", "integer"}}},
         {"undecodable", {{"type", "integer"}}}, {"latency_ms", {{"type", "number"}}}, {"occupancy_maps", {{"type", "integer"}}},
         {"clients", {{"type", "array"}}}}));

    timing_channel = server->add_channel(bridge_json_channel(
        "/glassfuse/bridge/frames", "glassfuse.BridgeFrameTiming",
        {{"header", {{"type", "object"}}}, {"published_ms", {{"type", "number"}}}, {"received_ms", {{"type", "number"}}},
         {"taken_ms", {{"type", "number"}}}, {"depth_queued_ms", {{"type", "number"}}}, {"queued_ms", {{"type", "number"}}}}));

    // The worker: every sample in arrival order, the bridge's status once a second. It serves no
    // parameters of its own (the node's go through ParameterClient on the server's thread).
    WorkerHooks<BridgeInput> hooks;
    hooks.process = [this](BridgeInput& in) { process(in); };
    hooks.diagnostics_period = [] { return std::chrono::steady_clock::duration(std::chrono::seconds(1)); };
    hooks.diagnostics = [this] { publish_status(); };
    hooks.thread_name = "gf_foxglove";
    worker = std::make_unique<ProcessWorker<BridgeInput>>(std::move(hooks), kFoxgloveBridgeQueue);

    auto topic = [&](const std::string& name) { return namespaced_topic(o.node_namespace, name); };
    if (parameters) {
      try {
        events = std::make_unique<EventReader>(participant, topic(o.topics.parameter_events_topic), "service_reader",
                                               [this](msg::ParameterEvent&& e) {
                                                 offer(BridgeInput::Kind::kEvent, &BridgeInput::event, e);
                                               });
      } catch (const dds::DdsError& e) {
        std::fprintf(stderr, "foxglove: no parameter updates (%s)\n", e.what());
      }
    }
    diagnostics = std::make_unique<DiagnosticsReader>(participant, topic(o.topics.diagnostics_topic), "service_reader",
                                                      [this](msg::Diagnostics&& d) {
                                                        offer(BridgeInput::Kind::kDiagnostics, &BridgeInput::diagnostics, d);
                                                      });
    map = std::make_unique<MapReader>(participant, topic(o.topics.map_topic), "map_reader",
                                      [this](msg::GlassMap&& m) { offer(BridgeInput::Kind::kMap, &BridgeInput::map, m); });
    try {
      pose = std::make_unique<PoseReader>(participant, topic(o.topics.pose_topic), "pose_reader",
                                          [this](msg::PoseStamped&& p) {
                                            offer(BridgeInput::Kind::kPose, &BridgeInput::pose, p);
                                          });
    } catch (const dds::DdsError& e) {
      std::fprintf(stderr, "foxglove: no camera pose (%s)\n", e.what());
      server->remove_channel(pose_channel);  // not advertised: a channel that can never carry anything
      server->remove_channel(tf_channel);
    }
    // The mapper's octree (transient local: the newest one also when the mapper ran before the
    // bridge). Its channels are advertised with the first map: without a mapper there are none.
    try {
      octomap = std::make_unique<OctomapReader>(participant, topic(o.octomap_topic), "octomap_reader",
                                                [this](msg::OctomapBinary&& m) {
                                                  offer(BridgeInput::Kind::kOctomap, &BridgeInput::octomap, m);
                                                });
    } catch (const dds::DdsError& e) {
      std::fprintf(stderr, "foxglove: no occupancy map (%s)\n", e.what());
    }
    FusedSubscriptionOptions source{topic(o.raw ? o.topics.fused_topic : o.topics.compressed_topic), !o.raw, false};
    // The listener only counts and hands the frame over; decoding and encoding run on the worker.
    fused = std::make_unique<FusedSubscription>(
        participant, source,
        [this](msg::FusedDepth&& f, size_t, const std::string&) {
          BridgeFrame frame;
          stamp_arrival(frame);
          std::swap(frame.fused, f);
          offer_frame(frame);
        },
        [this](msg::CompressedFusedDepth&& c, const std::string&) {
          BridgeFrame frame;
          stamp_arrival(frame);
          frame.compressed = true;
          std::swap(frame.packed, c);
          offer_frame(frame);
        });
    subscribed.store(true, std::memory_order_release);
  }

  ~Impl() {
    // Readers first, then the worker, so nothing publishes into a server that is going away. The
    // fused subscription goes after the worker, whose status reads its counts; a frame it offers
    // meanwhile only waits in the stopped worker's hand-off.
    pose.reset();
    map.reset();
    octomap.reset();
    diagnostics.reset();
    events.reset();
    worker->stop();
    fused.reset();
    server.reset();
  }

  // --- DDS listener threads: count, hand over, wake the worker. ---

  // When the node wrote the frame and when it came: the per-frame timing channel's first two
  // points. A frame delivered while the subscription is still being made has no writer time.
  void stamp_arrival(BridgeFrame& frame) {
    frame.received_ns = msg_conversion::wall_clock_ns();
    if (subscribed.load(std::memory_order_acquire)) frame.published_ns = fused->source_timestamp_ns();
  }

  void offer_frame(BridgeFrame& frame) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++counts.frames;
      if (frames.push(frame)) ++counts.superseded;  // the worker had not taken the one before: the newest wins
    }
    BridgeInput token;
    token.kind = BridgeInput::Kind::kFrame;
    offer_input(token);
  }

  template <class Message>
  void offer(BridgeInput::Kind kind, Message BridgeInput::*slot, Message& message) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      switch (kind) {
        case BridgeInput::Kind::kPose: ++counts.poses; break;
        case BridgeInput::Kind::kMap: ++counts.maps; break;
        case BridgeInput::Kind::kDiagnostics: ++counts.diagnostics; break;
        case BridgeInput::Kind::kOctomap: ++counts.octomaps; break;
        default: break;
      }
    }
    BridgeInput input;
    input.kind = kind;
    std::swap(input.*slot, message);
    offer_input(input);
  }

  // A full queue gives up its oldest sample: counted unless it was a frame's token (the frame itself
  // stays in the frames' hand-off and goes out with the next token).
  void offer_input(BridgeInput& input) {
    if (worker->offer(input) && input.kind != BridgeInput::Kind::kFrame) {
      std::lock_guard<std::mutex> lock(mutex);
      if (counts.queue_dropped++ == 0) std::fprintf(stderr, "foxglove: worker queue full, oldest sample dropped\n");
    }
  }

  // --- The worker thread. ---

  bool decode(BridgeFrame& frame) {
    std::string reason;
    if (decompressor.decompress(frame.packed, frame.fused, reason)) return true;
    std::lock_guard<std::mutex> lock(mutex);
    if (counts.undecodable++ == 0) std::fprintf(stderr, "compressed frame seq %llu refused: %s\n",
                                                static_cast<unsigned long long>(frame.packed.header().seq()), reason.c_str());
    return false;
  }

  void process(BridgeInput& in) {
    switch (in.kind) {
      case BridgeInput::Kind::kFrame: {
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (!frames.pop(working_frame)) return;  // taken with an earlier token already
        }
        const int64_t taken_ns = msg_conversion::wall_clock_ns();
        if (working_frame.compressed && !decode(working_frame)) return;
        on_fused(working_frame.fused);
        publish_timing(working_frame, taken_ns);
        break;
      }
      case BridgeInput::Kind::kPose: on_pose(in.pose); break;
      case BridgeInput::Kind::kMap: on_map(in.map); break;
      case BridgeInput::Kind::kDiagnostics: on_diagnostics(in.diagnostics); break;
      case BridgeInput::Kind::kEvent: on_event(in.event); break;
      case BridgeInput::Kind::kOctomap: on_octomap(in.octomap); break;
      case BridgeInput::Kind::kNone: break;
    }
  }

  std::vector<foxglove::Parameter> get(std::vector<std::string> names) {
    if (names.empty()) {  // the protocol's "all": the node's list first
      const auto listed = parameters->list({}, options.parameter_timeout);
      if (!listed.successful()) throw std::runtime_error(node + ": " + listed.reason());
      names = listed.names();
    }
    const auto reply = parameters->get(names, options.parameter_timeout);
    if (!reply.successful()) throw std::runtime_error(node + " refused getParameters: " + reply.reason());
    std::vector<foxglove::Parameter> out;
    for (const auto& p : reply.parameters()) {
      const auto v = param_messages::from_message(p.value());
      out.push_back({p.name(), v ? bridge_value(*v) : foxglove::ParameterValue{}});
    }
    return out;
  }

  std::vector<foxglove::Parameter> set(const std::vector<foxglove::Parameter>& batch) {
    std::vector<ParameterAssignment> assignments;
    std::vector<std::string> names;
    for (const auto& p : batch) {
      ParameterValue value;
      std::visit(
          [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (!std::is_same_v<T, std::monostate>) value = x;
          },
          p.value);
      assignments.push_back({p.name, value});
      names.push_back(p.name);
    }
    const auto reply = parameters->set(assignments, options.parameter_timeout);
    if (!reply.successful()) throw std::runtime_error(node + " refused setParameters: " + reply.reason());
    return get(names);  // the values now in force, also those the set left as they were
  }

  void on_event(const msg::ParameterEvent& e) {
    if (e.node() != node) return;
    std::vector<foxglove::Parameter> changed;
    for (const auto& p : e.changed()) {
      const auto v = param_messages::from_message(p.value());
      changed.push_back({p.name(), v ? bridge_value(*v) : foxglove::ParameterValue{}});
    }
    server->publish_parameter_values(changed);
  }

  void publish_json(foxglove::ChannelId channel, uint64_t log_time, const json& j) {
    if (!server->has_subscribers(channel)) return;
    const std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
    server->publish(channel, log_time, reinterpret_cast<const uint8_t*>(text.data()), text.size());
  }

  void publish_cdr(foxglove::ChannelId channel, uint64_t log_time, const std::vector<uint8_t>& bytes) {
    server->publish(channel, log_time, bytes.data(), bytes.size());
  }

  void on_fused(const msg::FusedDepth& f) {
    const auto stamp = static_cast<uint64_t>(msg_conversion::to_nanoseconds(f.header().stamp()));
    const double latency_ms =
        static_cast<double>(msg_conversion::wall_clock_ns() - static_cast<int64_t>(stamp)) * 1e-6;
    {
      std::lock_guard<std::mutex> lock(mutex);
      last_latency_ms = latency_ms;
    }
    // Worker thread only: the kept messages reuse their buffers frame after frame.
    if (server->has_subscribers(fused_channel)) {
      ros::fill_fused_depth_image(f, fused_image);
      fused_image.header().frame_id(options.channels.frame_id);
      publish_cdr(fused_channel, stamp, ros::encode_cdr(fused_image));
    }
    depth_queued_ns = msg_conversion::wall_clock_ns();
    if (server->has_subscribers(mask_channel)) {
      ros::fill_glass_mask_image(f, mask_image);
      mask_image.header().frame_id(options.channels.frame_id);
      publish_cdr(mask_channel, stamp, ros::encode_cdr(mask_image));
    }
    if (server->has_subscribers(detections_channel)) {
      publish_cdr(detections_channel, stamp, scene::detections_message(scene_detections(f), options.scene).cdr);
    }
    if (server->has_subscribers(sonar_channel)) {
      const double range = f.sonar_used() ? f.sonar_range() : NAN;
      publish_cdr(sonar_channel, stamp,
                  scene::sonar_cone_message(static_cast<int64_t>(stamp), range, options.sonar_field_of_view,
                                            options.sonar_max_range, options.scene)
                      .cdr);
    }
  }

  // Where a frame's time went, per frame, in ms after its stamp (the sensor's time): the node wrote
  // it, the bridge's listener had it, the worker took it, its depth image was queued to the clients,
  // all its channels were. A client subtracts `published_ms` from its own receipt (same clock):
  // node publish -> client, without the replay -> node hop and the node's processing.
  void publish_timing(const BridgeFrame& frame, int64_t taken_ns) {
    if (!server->has_subscribers(timing_channel)) return;
    const int64_t stamp = msg_conversion::to_nanoseconds(frame.fused.header().stamp());
    auto after = [stamp](int64_t t) { return t > 0 ? json(static_cast<double>(t - stamp) * 1e-6) : json(nullptr); };
    const auto& s = frame.fused.header().stamp();
    publish_json(timing_channel, static_cast<uint64_t>(stamp),
                 {{"header", {{"stamp", {{"sec", s.sec()}, {"nanosec", s.nanosec()}}}, {"seq", frame.fused.header().seq()}}},
                  {"published_ms", after(frame.published_ns)},
                  {"received_ms", after(frame.received_ns)},
                  {"taken_ms", after(taken_ns)},
                  {"depth_queued_ms", after(depth_queued_ns)},
                  {"queued_ms", after(msg_conversion::wall_clock_ns())}});
  }

  void on_pose(const msg::PoseStamped& p) {
    const auto stamp = static_cast<uint64_t>(msg_conversion::to_nanoseconds(p.header().stamp()));
    if (server->has_subscribers(pose_channel)) publish_cdr(pose_channel, stamp, ros::encode_cdr(ros::pose_of(p)));
    if (server->has_subscribers(tf_channel)) {
      const map_messages::PoseCheck checked = map_messages::read_pose(p);
      if (!checked.pose) {  // not finite, not a unit quaternion: no transform, counted
        std::lock_guard<std::mutex> lock(mutex);
        ++counts.poses_refused;
        return;
      }
      publish_cdr(tf_channel, stamp, scene::transform_message(*checked.pose, options.scene).cdr);
    }
  }

  void on_map(const msg::GlassMap& m) {
    const auto map_stamp = msg_conversion::to_nanoseconds(m.header().stamp());
    if (server->has_subscribers(pane_markers_channel)) {
      publish_cdr(pane_markers_channel, static_cast<uint64_t>(map_stamp),
                  scene::pane_map_message(scene_panes(m), map_stamp, options.scene).cdr);
    }
    json panes = json::array();
    for (const auto& p : m.panes()) {
      json polygon = json::array();
      for (const auto& v : p.polygon()) polygon.push_back({v.x(), v.y(), v.z()});
      panes.push_back({{"id", p.id()}, {"observations", p.observations()}, {"confirmed", p.confirmed()},
                       {"confidence", p.confidence()}, {"normal", {p.normal()[0], p.normal()[1], p.normal()[2]}},
                       {"offset", p.offset()}, {"polygon", polygon}});
    }
    publish_json(map_channel, static_cast<uint64_t>(msg_conversion::to_nanoseconds(m.header().stamp())),
                 {{"seq", m.header().seq()}, {"revision", m.revision()}, {"panes", panes}});
  }

  // The octree as record --mcap writes it: octomap_msgs/Octomap and its occupied voxels as a
  // CUBE_LIST. Both channels appear with the first map that reads; data that does not read as an
  // octree is counted, not sent.
  void on_octomap(const msg::OctomapBinary& o) {
    const std::string data(o.data().begin(), o.data().end());
    std::vector<scene::SceneVoxel> voxels;
    try {
      voxels = scene_voxels(data, o.resolution());
    } catch (const std::invalid_argument& e) {
      std::lock_guard<std::mutex> lock(mutex);
      if (counts.octomaps_refused++ == 0) std::fprintf(stderr, "foxglove: occupancy map seq %llu refused: %s\n",
                                                       static_cast<unsigned long long>(o.header().seq()), e.what());
      return;
    }
    if (!occupancy_advertised) {
      occupancy_channel = server->add_channel(bridge_scene_channel(options.scene.occupancy, "visualization_msgs/msg/MarkerArray"));
      octree_channel = server->add_channel(bridge_scene_channel(options.scene.octomap, "octomap_msgs/msg/Octomap"));
      occupancy_advertised = true;
    }
    const int64_t t = msg_conversion::to_nanoseconds(o.header().stamp());
    occupancy_pending = {scene::occupancy_markers_message(voxels, o.resolution(), t, options.scene),
                         scene::octomap_message(data, o.resolution(), t, options.scene)};
    occupancy_unsent = {true, true};
    send_occupancy();
  }

  // The mapper writes a map only when it changed (at most once a second): the newest one waits
  // here until its channel has a subscriber (a client subscribes after the advertisement that the
  // first map brought), so a viewer sees the map without waiting for the next change.
  void send_occupancy() {
    const foxglove::ChannelId ids[2] = {occupancy_channel, octree_channel};
    for (size_t i = 0; i < 2; ++i) {
      if (!occupancy_unsent[i] || !server->has_subscribers(ids[i])) continue;
      publish_cdr(ids[i], static_cast<uint64_t>(occupancy_pending[i].stamp_ns), occupancy_pending[i].cdr);
      occupancy_unsent[i] = false;
    }
  }

  void on_diagnostics(const msg::Diagnostics& d) {
    if (server->has_subscribers(diagnostic_array_channel)) {
      scene::SceneDiagnostic node_status;
      node_status.name = d.node();
      node_status.hardware_id = "glassfuse";
      node_status.level = d.deadline_misses() > 0 ? scene::DiagnosticLevel::kWarn : scene::DiagnosticLevel::kOk;
      node_status.message = std::to_string(d.frames_out()) + " of " + std::to_string(d.frames_in()) + " frames out";
      node_status.values = {{"frames_in", std::to_string(d.frames_in())},
                            {"frames_out", std::to_string(d.frames_out())},
                            {"deadline_misses", std::to_string(d.deadline_misses())},
                            {"processing_p50_ms", std::to_string(d.processing_p50_ms())},
                            {"processing_p99_ms", std::to_string(d.processing_p99_ms())},
                            {"sonar_age_s", std::to_string(d.sonar_age())}};
      for (const auto* group : {&d.dropped(), &d.rejected(), &d.conditions(), &d.link()}) {
        const char* prefix = group == &d.dropped() ? "dropped." : group == &d.rejected() ? "rejected." : group == &d.conditions() ? "condition." : "link.";
        const auto kv = bridge_key_values(*group, prefix);
        node_status.values.insert(node_status.values.end(), kv.begin(), kv.end());
      }
      const auto stamp = msg_conversion::to_nanoseconds(d.header().stamp());
      publish_cdr(diagnostic_array_channel, static_cast<uint64_t>(stamp),
                  scene::diagnostics_message({node_status}, stamp, options.scene).cdr);
    }
    publish_json(diagnostics_channel, static_cast<uint64_t>(msg_conversion::to_nanoseconds(d.header().stamp())),
                 {{"node", d.node()},
                  {"frames_in", d.frames_in()},
                  {"frames_out", d.frames_out()},
                  {"dropped", bridge_counters(d.dropped())},
                  {"rejected", bridge_counters(d.rejected())},
                  {"conditions", bridge_counters(d.conditions())},
                  {"link", bridge_counters(d.link())},
                  {"sonar_age_s", bridge_number(d.sonar_age())},
                  {"deadline_misses", d.deadline_misses()},
                  {"processing_p50_ms", bridge_number(d.processing_p50_ms())},
                  {"processing_p99_ms", bridge_number(d.processing_p99_ms())}});
  }

  FoxgloveBridgeCounts snapshot() const {
    FoxgloveBridgeCounts c;
    {
      std::lock_guard<std::mutex> lock(mutex);
      c = counts;
    }
    if (subscribed.load(std::memory_order_acquire)) {  // the worker's first status may come before it
      c.loss = fused->loss();
      c.undecodable += fused->undecodable();
    }
    c.server = server->totals();
    return c;
  }

  void publish_status() {
    if (occupancy_advertised) send_occupancy();
    const auto c = snapshot();
    json clients = json::array();
    for (const auto& s : server->clients()) {
      clients.push_back({{"id", s.id}, {"remote", s.remote}, {"sent", s.sent}, {"dropped", s.dropped}});
    }
    double latency = 0;
    {
      std::lock_guard<std::mutex> lock(mutex);
      latency = last_latency_ms;
    }
    publish_json(status_channel, static_cast<uint64_t>(msg_conversion::wall_clock_ns()),
                 {{"frames", c.frames}, {"missing", c.loss.missing}, {"late", c.loss.late},
                  {"undecodable", c.undecodable}, {"latency_ms", bridge_number(latency)},
                  {"clients_dropped", c.server.dropped}, {"superseded", c.superseded},
                  {"queue_dropped", c.queue_dropped}, {"occupancy_maps", c.octomaps},
                  {"occupancy_refused", c.octomaps_refused}, {"clients", clients}});
  }

  FoxgloveBridgeOptions options;
  std::string node;
  ProcessParticipant process_participant;  // first: every DDS entity below is made from it
  std::unique_ptr<ParameterClient> parameters;  // used by the server's parameter thread: outlives the server
  std::unique_ptr<foxglove::Server> server;
  foxglove::ChannelId fused_channel = 0, mask_channel = 0, pose_channel = 0, map_channel = 0,
                      diagnostics_channel = 0, status_channel = 0, detections_channel = 0, tf_channel = 0,
                      pane_markers_channel = 0, sonar_channel = 0, diagnostic_array_channel = 0, timing_channel = 0;
  mutable std::mutex mutex;
  FoxgloveBridgeCounts counts;  // under mutex
  double last_latency_ms = NAN;  // under mutex
  Handoff<BridgeFrame> frames{1};  // under mutex: newest wins
  BridgeFrame working_frame;  // worker thread only
  bool occupancy_advertised = false;  // worker thread only, as the four below
  foxglove::ChannelId occupancy_channel = 0, octree_channel = 0;
  std::array<scene::SceneMessage, 2> occupancy_pending;  // the newest map's markers and octree
  std::array<bool, 2> occupancy_unsent{{false, false}};
  int64_t depth_queued_ns = 0;  // worker thread only: the current frame's depth image went to the clients
  msg_conversion::FusedDecompressor decompressor;  // worker thread only
  sensor_msgs::msg::Image fused_image, mask_image;  // worker thread only
  std::unique_ptr<ProcessWorker<BridgeInput>> worker;  // before the readers, which offer to it
  std::unique_ptr<EventReader> events;
  std::unique_ptr<DiagnosticsReader> diagnostics;
  std::unique_ptr<MapReader> map;
  std::unique_ptr<OctomapReader> octomap;
  std::unique_ptr<PoseReader> pose;
  std::unique_ptr<FusedSubscription> fused;
  std::atomic<bool> subscribed{false};  // `fused` is made (the worker's status reads it)
};

FoxgloveBridge::FoxgloveBridge(foxglove::ServerOptions server, const FoxgloveBridgeOptions& options)
    : impl_(std::make_unique<Impl>(std::move(server), options)) {}

FoxgloveBridge::~FoxgloveBridge() = default;

uint16_t FoxgloveBridge::port() const { return impl_->server->port(); }

FoxgloveBridgeCounts FoxgloveBridge::counts() const { return impl_->snapshot(); }

}  // namespace glassfuse::dds_tools
