#include "glassfuse/components/mapper_component.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>

#include "FusedDepthPubSubTypes.h"
#include "OctomapBinaryPubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "glassfuse/components/latency_window.hpp"
#include "glassfuse/components/map_messages.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/process_skeleton.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/errors.hpp"
#include "glassfuse/io/atomic_file.hpp"
#include "glassfuse/io/parameter_file.hpp"

namespace glassfuse {

namespace {

using Clock = std::chrono::steady_clock;
using FusedReader = dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>;
using PoseReader = dds::Reader<msg::PoseStamped, msg::PoseStampedPubSubType>;
using OctomapWriter = dds::Writer<msg::OctomapBinary, msg::OctomapBinaryPubSubType>;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

MapperParameters initial_parameters(const MapperOptions& options) {
  std::vector<ParameterAssignment> batch;
  if (!options.parameter_file.empty()) batch = io::read_parameter_file(options.parameter_file, options.node_name);
  batch.insert(batch.end(), options.overrides.begin(), options.overrides.end());
  MapperParameters p = apply_mapper_parameters(MapperParameters{}, batch, ReadOnly::kAllow);
  p.save = false;  // a trigger: at start there is nothing to save yet
  return p;
}

// Asynchronous: a map of megabytes is sent by Fast DDS's own thread, never by the mapper's worker.
std::unique_ptr<OctomapWriter> make_octomap_writer(dds::Participant& participant, const std::string& topic) {
  auto qos = participant.writer_qos("octomap_writer");
  qos.publish_mode().kind = eprosima::fastdds::dds::ASYNCHRONOUS_PUBLISH_MODE;
  return std::make_unique<OctomapWriter>(participant, topic, qos, "profile 'octomap_writer'");
}

}  // namespace

struct MapperComponent::Impl {
  Impl(const MapperOptions& options, const std::string& fqn)
      : fqn(fqn), ns(options.node_namespace), params(initial_parameters(options)), map(params.occupancy) {
    const MapperParameters& p = params;
    if (options.ros2) check_mapper_ros2_topics(*options.ros2, ns);  // before any DDS entity exists
    participant = &*process_participant.emplace(options.participant, options.transport);
    octomap_writer = make_octomap_writer(*participant, topic(p.octomap_topic));
    services = std::make_unique<ProcessServices>(
        *participant, fqn,
        ServiceTopics{topic(p.diagnostics_topic), topic(p.parameter_request_topic), topic(p.parameter_reply_topic),
                      topic(p.parameter_events_topic)},
        ParameterTableAccess{&mapper_parameter_descriptors(),
                             [this](const std::string& name) { return get_mapper_parameter(copy_parameters(), name); },
                             [this](const std::vector<ParameterAssignment>& batch) { return set(batch); }});
    // Before the worker, which publishes the empty map of the start on it too (its pose callback
    // touches only what the member initialisers made).
    if (options.ros2) {
      ros2 = std::make_unique<MapperRos2Wire>(*participant, *options.ros2, ns,
                                              [this](const msg::PoseStamped& m) { on_pose(m); });
    }
    // The worker: parameter requests, the newest frame, the map when due, diagnostics.
    WorkerHooks<msg::FusedDepth> hooks;
    hooks.serve = [this](msg::ParameterRequest& r) { services->serve(r); };
    hooks.process = [this](msg::FusedDepth& f) { integrate(f); };
    hooks.after = [this] { publish_if_due(); };
    hooks.wake_at = [this]() -> std::optional<Clock::time_point> {
      if (map_revision == published_revision) return std::nullopt;  // nothing new to publish
      return next_publish;
    };
    hooks.diagnostics_period = [this] { return seconds(copy_parameters().diagnostics_period_s); };
    hooks.diagnostics = [this] { publish_diagnostics(); };
    worker = std::make_unique<ProcessWorker<msg::FusedDepth>>(std::move(hooks));
    services->listen([this](msg::ParameterRequest&& r) { worker->request(std::move(r)); });
    if (!options.ros2) {
      pose_reader = std::make_unique<PoseReader>(*participant, topic(p.pose_topic), "pose_reader",
                                                 [this](msg::PoseStamped&& m) { on_pose(m); });
    }
    // Reliable, as the recorder: every frame the link carries reaches the hand-off, which keeps the newest.
    fused_reader = std::make_unique<FusedReader>(*participant, topic(p.fused_topic), "fused_reader_reliable",
                                                 [this](msg::FusedDepth&& f) { on_frame(f); });
  }

  ~Impl() {
    fused_reader.reset();  // readers first, so no callback runs into a stopping worker
    pose_reader.reset();
    if (ros2) ros2->stop_reading();  // its writer stays until the worker is done
    services->stop_listening();
    worker->stop();
  }

  std::string topic(const std::string& name) const { return namespaced_topic(ns, name); }

  // --- DDS listener threads: copy out, count, wake the worker. ---

  void on_frame(msg::FusedDepth& frame) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.frames_in;
    }
    if (worker->offer(frame)) count_dropped("superseded");  // still integrating the one before: the newest wins
  }

  void on_pose(const msg::PoseStamped& message) {
    const auto check = map_messages::read_pose(message);
    std::lock_guard<std::mutex> lock(mutex);
    if (check.pose) {
      poses.push(*check.pose);
    } else {
      ++stats.rejected[check.reason];
    }
  }

  void count_dropped(const char* reason) {
    std::lock_guard<std::mutex> lock(mutex);
    ++stats.dropped[reason];
  }

  void integrate(const msg::FusedDepth& frame) {
    std::string reason;
    if (!msg_conversion::read_fused_depth(frame, depth_mm, mask, reason)) {
      count_dropped("undecodable");
      return;
    }
    const MapperParameters p = copy_parameters();
    const int64_t stamp_ns = msg_conversion::to_nanoseconds(frame.header().stamp());
    std::optional<CameraPose> pose;
    {
      std::lock_guard<std::mutex> lock(mutex);
      pose = poses.at(stamp_ns, static_cast<int64_t>(p.max_pose_age_s * 1e9));
    }
    if (!pose) {
      count_dropped("no_pose");
      return;
    }
    depth_mm.convertTo(depth_m, CV_32FC1, 1e-3);  // 0 (no return) stays 0
    occupancy::IntegrationStats integration;
    size_t occupied = 0;
    try {
      std::lock_guard<std::mutex> lock(map_mutex);
      integration = map.integrate(depth_m, mask, p.camera, *pose);
      occupied = map.occupied_count();
    } catch (const std::invalid_argument&) {
      count_dropped("undecodable");  // cannot happen for a frame read_fused_depth accepted; counted all the same
      return;
    }
    last_stamp_ns = stamp_ns;
    ++map_revision;
    std::lock_guard<std::mutex> lock(mutex);
    ++stats.frames_integrated;
    stats.occupied_cells = occupied;
    latencies.add(integration.elapsed_us * 1e-3);
  }

  // At most every publish_period_s, and only a map that changed: the topic keeps the last one.
  void publish_if_due() {
    const auto now = Clock::now();
    if (map_revision == published_revision || now < next_publish) return;
    const MapperParameters p = copy_parameters();
    std::string data;
    {
      std::lock_guard<std::mutex> lock(map_mutex);
      data = map.binary_data();
    }
    octomap_message.header().stamp(msg_conversion::to_time(last_stamp_ns));
    octomap_message.header().frame_id(p.frame_id);
    octomap_message.header().seq(++octomap_seq);
    octomap_message.binary(true);
    octomap_message.id("OcTree");
    octomap_message.resolution(p.occupancy.resolution_m);
    octomap_message.data().assign(data.begin(), data.end());
    const bool written = octomap_writer->write(octomap_message);
    const bool ros2_written = !ros2 || ros2->write(octomap_message);
    published_revision = map_revision;
    next_publish = now + seconds(p.publish_period_s);
    std::lock_guard<std::mutex> lock(mutex);
    if (written) {
      ++stats.publications;
    } else {
      ++stats.dropped["octomap_write_failed"];
    }
    if (!ros2) return;
    if (ros2_written) {
      ++stats.ros2_publications;
    } else {
      ++stats.dropped["ros2_octomap_write_failed"];
    }
  }

  size_t save(const std::string& path) {
    std::string bytes;
    {
      std::lock_guard<std::mutex> lock(map_mutex);
      bytes = map.bt_file();
    }
    io::write_file_atomically(path, bytes);
    std::lock_guard<std::mutex> lock(mutex);
    ++stats.saves;
    return bytes.size();
  }

  MapperDiagnostics snapshot() const {
    std::lock_guard<std::mutex> lock(mutex);
    MapperDiagnostics s = stats;
    s.integrate_p50_ms = latencies.quantile(0.5);
    s.integrate_p99_ms = latencies.quantile(0.99);
    s.octomap_readers = octomap_writer ? octomap_writer->matched() : 0;
    s.ros2_octomap_readers = ros2 ? ros2->octomap_readers() : 0;
    return s;
  }

  void publish_diagnostics() {
    const MapperDiagnostics s = snapshot();
    msg::Diagnostics d;
    d.frames_in(s.frames_in);
    d.frames_out(s.frames_integrated);
    d.dropped(msg_conversion::to_counters(s.dropped));
    d.rejected(msg_conversion::to_counters(s.rejected));
    d.conditions(msg_conversion::to_counters({{"occupied_cells", s.occupied_cells}, {"saves", s.saves}}));
    d.sonar_age(std::nanf(""));  // the mapper reads no sonar
    d.processing_p50_ms(static_cast<float>(s.integrate_p50_ms));
    d.processing_p99_ms(static_cast<float>(s.integrate_p99_ms));
    Counters link{{"octomap_readers", static_cast<uint64_t>(s.octomap_readers)}, {"octomap_out", s.publications}};
    if (fused_reader && fused_reader->lost() > 0) link["fused.sample_lost"] = fused_reader->lost();
    if (ros2) {
      link["ros2_octomap_readers"] = static_cast<uint64_t>(s.ros2_octomap_readers);
      link["ros2_octomap_out"] = s.ros2_publications;
      if (ros2->pose_lost() > 0) link["pose.sample_lost"] = ros2->pose_lost();
    }
    d.link(msg_conversion::to_counters(link));
    services->write_diagnostics(d);
  }

  // --- Parameter service (worker thread: a set lands between two integrations). ---

  // mapper.save true writes the file before the reply, so the reply says whether it was written.
  std::vector<std::pair<std::string, ParameterValue>> set(const std::vector<ParameterAssignment>& batch) {
    const MapperParameters before = copy_parameters();
    MapperParameters after = apply_mapper_parameters(before, batch, ReadOnly::kRefuse);
    if (after.save) {
      try {
        save(after.save_path);
      } catch (const std::exception& e) {
        throw ParameterError("mapper.save", e.what());
      }
      after.save = false;
    }
    {
      std::lock_guard<std::mutex> lock(params_mutex);
      params = after;
    }
    std::vector<std::pair<std::string, ParameterValue>> changed;
    for (const auto& name : changed_mapper_parameters(before, after)) {
      changed.emplace_back(name, get_mapper_parameter(after, name));
    }
    return changed;
  }

  MapperParameters copy_parameters() const {
    std::lock_guard<std::mutex> lock(params_mutex);
    return params;
  }

  const std::string fqn;
  const std::string ns;

  mutable std::mutex params_mutex;
  MapperParameters params;

  mutable std::mutex map_mutex;  // the worker integrates; save() and the accessors read between frames
  occupancy::OccupancyMap map;

  std::optional<ProcessParticipant> process_participant;  // the caller's or its own
  dds::Participant* participant = nullptr;
  std::unique_ptr<OctomapWriter> octomap_writer;
  std::unique_ptr<ProcessServices> services;  // diagnostics and the parameter service
  std::unique_ptr<PoseReader> pose_reader;
  std::unique_ptr<MapperRos2Wire> ros2;  // --ros2: the pose's reader instead of pose_reader, and the Octomap's writer
  std::unique_ptr<FusedReader> fused_reader;

  mutable std::mutex mutex;  // guards the four below
  PoseHistory poses{256};
  MapperDiagnostics stats;  // quantiles and readers are filled in by snapshot()
  mutable LatencyWindow latencies{256};  // quantile() sorts a copy it keeps

  // Worker thread only.
  cv::Mat depth_mm, depth_m, mask;
  msg::OctomapBinary octomap_message;
  uint64_t map_revision = 0, published_revision = ~uint64_t{0};  // none yet: the empty map goes out first
  Clock::time_point next_publish{};
  int64_t last_stamp_ns = 0;
  uint64_t octomap_seq = 0;
  std::unique_ptr<ProcessWorker<msg::FusedDepth>> worker;  // last: its thread uses everything above
};

MapperComponent::MapperComponent(const MapperOptions& options) {
  fqn_ = fully_qualified_node_name(options.node_namespace, options.node_name);
  impl_ = std::make_unique<Impl>(options, fqn_);
}

MapperComponent::~MapperComponent() = default;

std::string MapperComponent::topic(const std::string& name) const { return impl_->topic(name); }

MapperParameters MapperComponent::parameters() const { return impl_->copy_parameters(); }

MapperDiagnostics MapperComponent::diagnostics() const { return impl_->snapshot(); }

std::vector<occupancy::OccupiedCell> MapperComponent::occupied_cells() const {
  std::lock_guard<std::mutex> lock(impl_->map_mutex);
  return impl_->map.occupied_cells();
}

std::string MapperComponent::binary_data() const {
  std::lock_guard<std::mutex> lock(impl_->map_mutex);
  return impl_->map.binary_data();
}

size_t MapperComponent::save(const std::string& path) { return impl_->save(path); }

bool MapperComponent::wait_for_ros2_peers(int pose_writers, int octomap_readers, int timeout_ms) const {
  const auto timeout = std::chrono::milliseconds(timeout_ms);
  return impl_->ros2 && impl_->ros2->wait_for_pose_writers(pose_writers, timeout) &&
         impl_->ros2->wait_for_readers(octomap_readers, timeout);
}

bool MapperComponent::wait_for_peers(int fused_writers, int octomap_readers, int timeout_ms) const {
  const auto timeout = std::chrono::milliseconds(timeout_ms);
  return impl_->fused_reader->wait_for_writers(fused_writers, timeout) &&
         impl_->octomap_writer->wait_for_readers(octomap_readers, timeout);
}

}  // namespace glassfuse
