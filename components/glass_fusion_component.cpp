#include "glassfuse/components/glass_fusion_component.hpp"

#include <pthread.h>

#include <chrono>
#include <cmath>
#include <optional>

#include <opencv2/core/utility.hpp>

#include "CompressedFusedDepthPubSubTypes.h"
#include "DepthFramePubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "GlassMapPubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "RangePubSubTypes.h"
#include "glassfuse/components/compressed_conversion.hpp"
#include "glassfuse/components/latency_window.hpp"
#include "glassfuse/components/map_messages.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/process_skeleton.hpp"
#include "glassfuse/components/ros2_wire.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/errors.hpp"
#include "glassfuse/io/map_file.hpp"
#include "glassfuse/io/parameter_file.hpp"
#include "glassfuse/map/map_stage.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/sonar_history.hpp"

namespace glassfuse {

namespace {

using Clock = std::chrono::steady_clock;
using DepthReader = dds::Reader<msg::DepthFrame, msg::DepthFramePubSubType>;
using RangeReader = dds::Reader<msg::Range, msg::RangePubSubType>;
using FusedWriter = dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType>;
using CompressedWriter = dds::Writer<msg::CompressedFusedDepth, msg::CompressedFusedDepthPubSubType>;
using PoseReader = dds::Reader<msg::PoseStamped, msg::PoseStampedPubSubType>;
using MapWriter = dds::Writer<msg::GlassMap, msg::GlassMapPubSubType>;

using msg_conversion::to_counters;

NodeParameters initial_parameters(const GlassFusionOptions& options) {
  std::vector<ParameterAssignment> batch;
  if (!options.parameter_file.empty()) batch = io::read_parameter_file(options.parameter_file, options.node_name);
  batch.insert(batch.end(), options.overrides.begin(), options.overrides.end());
  return apply_node_parameters(NodeParameters{}, batch, ReadOnly::kAllow);
}

// The radio-link writer: its profile (synchronous unless the profile says otherwise: the
// publisher thread already keeps the write off the worker, and Fast DDS 2.9's asynchronous
// sender thread cost the node about 1 % of a core at 10 Hz, docs/performance.md); with a bandwidth
// cap, asynchronous through the participant's flow controller, which Fast DDS requires.
std::unique_ptr<CompressedWriter> make_compressed_writer(dds::Participant& participant, const std::string& topic,
                                                         int64_t max_bytes_per_s) {
  auto qos = participant.writer_qos("fused_compressed_writer");
  if (max_bytes_per_s > 0) {
    if (participant.options().remote_max_bytes_per_s != max_bytes_per_s) {
      throw dds::DdsError("remote.max_bytes_per_s " + std::to_string(max_bytes_per_s) +
                          " needs a participant created with the same cap (TransportOptions::remote_max_bytes_per_s)");
    }
    qos.publish_mode().flow_controller_name = dds::kRemoteFlowController;
    qos.publish_mode().kind = eprosima::fastdds::dds::ASYNCHRONOUS_PUBLISH_MODE;
  }
  return std::make_unique<CompressedWriter>(participant, topic, qos, "profile 'fused_compressed_writer'");
}

}  // namespace

struct GlassFusionComponent::Impl {
  Impl(const GlassFusionOptions& options, const std::string& fqn)
      : fqn(fqn), ns(options.node_namespace), params(initial_parameters(options)),
        pipeline(params.pipeline), map_stage(params.pipeline.map) {
    params.pipeline.map.reset = false;  // a trigger, done by constructing the stage
    // Before any thread or entity exists: a bad prior map refuses the start (io::DatasetError).
    if (!params.pipeline.map.prior_file.empty()) map_stage.load_prior(io::read_prior_panes(params.pipeline.map.prior_file));
    const ComponentParameters& c = params.component;
    dds::TransportOptions transport = options.transport;
    transport.remote_max_bytes_per_s = c.remote_max_bytes_per_s;
    participant = &*process_participant.emplace(options.participant, transport);
    remote_every_nth.store(c.remote_every_nth);
    publish_inline = !options.publisher_thread;
    // Writers before readers: a frame may arrive as soon as the depth reader exists.
    fused_writer = std::make_unique<FusedWriter>(*participant, topic(c.fused_topic), "fused_writer");
    compressed_writer = make_compressed_writer(*participant, topic(c.compressed_topic), c.remote_max_bytes_per_s);
    services = std::make_unique<ProcessServices>(
        *participant, fqn,
        ServiceTopics{topic(c.diagnostics_topic), topic(c.parameter_request_topic), topic(c.parameter_reply_topic),
                      topic(c.parameter_events_topic)},
        ParameterTableAccess{&node_parameter_descriptors(),
                             [this](const std::string& name) { return get_node_parameter(copy_parameters(), name); },
                             [this](const std::vector<ParameterAssignment>& batch) { return set(batch); }});
    map_writer = std::make_unique<MapWriter>(*participant, topic(c.map_topic), "map_writer");
    // Named, so per-thread CPU (bench_system, top -H, perf) tells them from Fast DDS's threads.
    if (!publish_inline) {
      publisher = std::thread([this] {
        pthread_setname_np(pthread_self(), "gf_publisher");
        publish_loop();
      });
    }
    // The worker: parameter requests, then the newest frame, then the map when due, then diagnostics.
    WorkerHooks<msg::DepthFrame> hooks;
    hooks.serve = [this](msg::ParameterRequest& r) { services->serve(r); };
    hooks.process = [this](msg::DepthFrame& f) { process(f); };
    hooks.after = [this] { publish_map_if_due(); };
    hooks.diagnostics_period = [this] { return period(); };
    hooks.diagnostics = [this] { publish_diagnostics(); };
    hooks.thread_name = "gf_worker";
    worker = std::make_unique<ProcessWorker<msg::DepthFrame>>(std::move(hooks));
    services->listen([this](msg::ParameterRequest&& r) { worker->request(std::move(r)); });
    if (options.ros2) {
      ros::check_topics(*options.ros2, ns);
      ros2_outputs = std::make_unique<Ros2Outputs>(*participant, *options.ros2, ns);
      ros2_inputs = std::make_unique<Ros2Inputs>(
          *participant, *options.ros2, ns,
          Ros2InputCallbacks{[this](msg::DepthFrame& f) { on_frame(f); }, [this](const msg::Range& r) { on_range(r); },
                             [this](const msg::PoseStamped& p) { on_pose(p); },
                             [this](const std::string& reason) { on_frame_rejected(reason); },
                             [this](uint32_t width, uint32_t height, size_t bytes) {
                               return refuse_too_large(width, height, bytes);
                             },
                             [this](const std::string& reason) { count_rejected(reason.c_str()); }},
          options.ros2_amplitude_wait);
      return;
    }
    range_reader = std::make_unique<RangeReader>(*participant, topic(c.range_topic), "range_reader",
                                                 [this](msg::Range&& r) { on_range(r); });
    pose_reader = std::make_unique<PoseReader>(*participant, topic(c.pose_topic), "pose_reader",
                                               [this](msg::PoseStamped&& p) { on_pose(p); });
    depth_reader = std::make_unique<DepthReader>(
        *participant, topic(c.depth_topic), "depth_reader", [this](msg::DepthFrame&& f) { on_frame(f); },
        [this] {
          // Fast DDS keeps firing the deadline after the last writer left (a replay that ended): that
          // idle time is no camera stall, so only a miss with a camera still matched counts.
          if (depth_reader && depth_reader->matched() > 0) deadline_misses.fetch_add(1);
        });
  }

  ~Impl() {
    // Readers first, so no callback runs into a stopping worker.
    ros2_inputs.reset();
    depth_reader.reset();
    pose_reader.reset();
    range_reader.reset();
    services->stop_listening();
    worker->stop();
    {
      std::lock_guard<std::mutex> lock(out_mutex);
      out_stopping = true;
    }
    out_wake.notify_all();
    if (publisher.joinable()) publisher.join();  // after the worker: the last frame still goes out
  }

  std::string topic(const std::string& name) const { return namespaced_topic(ns, name); }

  // --- DDS listener threads: copy out, count, wake the worker. Never the pipeline here. ---

  void on_frame(msg::DepthFrame& frame) {
    if (refuse_too_large(frame)) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.frames_in;
    }
    // Swapped, not moved: the reader's sample keeps a buffer, so steady state reuses three of them.
    if (worker->offer(frame)) {
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.dropped["superseded"];  // the worker was busy: the newest frame wins
    }
  }

  // Above input.max_width/max_height (or carrying more bytes than such a frame could): counted as
  // too_large and its buffer freed here, so the node's memory returns to its steady state.
  bool refuse_too_large(msg::DepthFrame& frame) {
    if (!refuse_too_large(frame.width(), frame.height(), frame.data().size())) return false;
    msg_conversion::release_buffers(frame);
    return true;
  }

  // Counts the refusal; the caller frees the buffer.
  bool refuse_too_large(uint32_t width, uint32_t height, size_t bytes) {
    int max_width = 0, max_height = 0;
    {
      std::lock_guard<std::mutex> lock(params_mutex);
      max_width = params.component.max_width;
      max_height = params.component.max_height;
    }
    if (!msg_conversion::exceeds_size_limit(width, height, bytes, max_width, max_height)) return false;
    std::lock_guard<std::mutex> lock(mutex);
    ++stats.frames_in;
    ++stats.rejected["too_large"];
    return true;
  }

  void on_frame_rejected(const std::string& reason) {
    std::lock_guard<std::mutex> lock(mutex);
    ++stats.frames_in;
    ++stats.rejected[reason];
  }

  void on_range(const msg::Range& range) {
    const auto check = msg_conversion::read_range(range);
    std::lock_guard<std::mutex> lock(mutex);
    if (!check.reading) {
      ++stats.rejected[check.reason];
      return;
    }
    sonar.push(*check.reading);
  }

  void on_pose(const msg::PoseStamped& message) {
    const auto check = map_messages::read_pose(message);
    std::lock_guard<std::mutex> lock(mutex);
    if (!check.pose) {
      ++stats.rejected[check.reason];
      return;
    }
    poses.push(*check.pose);
  }

  std::chrono::steady_clock::duration period() const {
    std::lock_guard<std::mutex> lock(params_mutex);
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(params.component.diagnostics_period_s));
  }

  void count_rejected(const char* reason) {
    std::lock_guard<std::mutex> lock(mutex);
    ++stats.rejected[reason];
  }

  void process(const msg::DepthFrame& frame) {
    const auto start = Clock::now();
    const auto check = msg_conversion::view_depth_frame(frame);
    if (!check.view) {
      count_rejected(check.reason);
      return;
    }
    // A bad amplitude plane costs only the plane: the frame goes on from depth alone.
    if (check.amplitude_reason != nullptr) count_rejected(check.amplitude_reason);
    std::optional<SonarReading> reading;
    std::optional<CameraPose> pose;
    {
      std::lock_guard<std::mutex> lock(mutex);
      reading = sonar.at_or_before(check.view->stamp_ns);
      pose = poses.at(check.view->stamp_ns, static_cast<int64_t>(map_stage_params().max_pose_age_s * 1e9));
      const auto newest = sonar.newest();
      stats.sonar_age_s = newest ? static_cast<double>(check.view->stamp_ns - newest->stamp_ns) * 1e-9 : -1.0;
    }
    // The pipeline writes the fused depth and mask straight into the outgoing message (its
    // buffers circulate between three messages, so they are set again for every frame).
    const cv::Mat& depth = check.view->depth;
    fused.depth().resize(depth.total() * depth.elemSize());
    fused.glass_mask().resize(depth.total());
    pipeline.set_output(cv::Mat(depth.rows, depth.cols, depth.type(), fused.depth().data()),
                        cv::Mat(depth.rows, depth.cols, CV_8UC1, fused.glass_mask().data()));
    const PipelineResult* result = nullptr;
    try {
      pipeline.process(*check.view, reading);
      // The map draws into the pipeline's own result: no copy of the images when a pane is in view.
      map_stage.apply_in_place(pipeline.last_result(), pipeline.filtered_metres(), check.view->intrinsics,
                               check.view->stamp_ns, pose, pipeline.unfiltered_metres());
      result = &pipeline.last_result();
    } catch (const InputError& e) {
      count_rejected(input_error_name(e.code()));
      return;
    }
    const auto processing_us = static_cast<uint32_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start).count());
    msg_conversion::fill_fused_depth(frame, *result, processing_us, fused);
    {
      std::lock_guard<std::mutex> lock(mutex);
      latencies.add(processing_us * 1e-3);
      ++stats.conditions[std::string("sonar_") + sonar_status_name(result->sonar)];
      if (result->tracker_reset) ++stats.conditions["tracker_reset"];
      if (!result->detections.empty()) ++stats.conditions["glass_detected"];
      if (!check.view->amplitude.empty()) ++stats.conditions["amplitude_received"];
      const MapFrameStats& m = map_stage.last_frame();
      if (m.status != MapFrameStatus::kDisabled) ++stats.conditions[std::string("map_") + map_frame_status_name(m.status)];
      if (m.filled_pixels > 0) ++stats.conditions["map_filled"];
    }
    last_frame_stamp_ns = check.view->stamp_ns;
    if (publish_inline) {
      publish(fused);
      return;
    }
    bool overwritten = false;
    {
      std::lock_guard<std::mutex> lock(out_mutex);
      overwritten = out_full;
      std::swap(out_slot, fused);  // buffers circulate between three messages: no copy, no allocation
      out_full = true;
    }
    out_wake.notify_one();
    if (overwritten) {
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.dropped["publish_superseded"];  // the publisher was still sending: the newest frame wins
    }
  }

  // --- The publisher thread: the network's waits (a new reader, a full link) stall only it. ---

  void publish_loop() {
    std::unique_lock<std::mutex> lock(out_mutex);
    while (true) {
      out_wake.wait(lock, [this] { return out_stopping || out_full || map_full; });
      if (!out_full && !map_full) break;  // stopping, and the last frame and map are out
      const bool frame = out_full, map = map_full;
      if (frame) std::swap(sending, out_slot);
      if (map) std::swap(map_sending, map_slot);
      out_full = map_full = false;
      lock.unlock();
      if (frame) publish(sending);
      if (map) map_writer->write(map_sending);
      lock.lock();
    }
  }

  // Raw frame to every reader; compressed copy only while a remote reader listens, every n-th.
  void publish(const msg::FusedDepth& out) {
    bool written = fused_writer->write(out);
    if (ros2_outputs) written = ros2_outputs->write(out) && written;
    int remote = 0;  // 0 not due, 1 written, -1 refused
    if (compressed_writer->matched() > 0 && remote_frames++ % static_cast<uint64_t>(remote_every_nth.load()) == 0) {
      const size_t not_binary = compressor.compress(out, compressed_seq, compressed);
      remote = compressed_writer->write(compressed) ? 1 : -1;
      if (remote > 0) ++compressed_seq;  // only what left counts, so a gap at the reader is link loss
      if (not_binary > 0) {
        std::lock_guard<std::mutex> lock(mutex);
        ++stats.rejected["mask_not_binary"];
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (written) {
      ++stats.frames_out;
    } else {
      ++stats.dropped["write_failed"];
    }
    if (remote > 0) {
      ++stats.remote_out;
      stats.remote_bytes += compressed.depth().size() + compressed.glass_mask().size();
    } else if (remote < 0) {
      ++stats.dropped["remote_write_failed"];
    }
  }

  const MapParams& map_stage_params() const { return pipeline.parameters().map; }

  // On the worker: the map when a pane was confirmed or dropped (or the map cleared), and every
  // map.publish_period_s while the map is on. Transient-local: a late subscriber gets the last one.
  // Written by the publisher thread (newest map wins), so a new reader's first write costs no frame.
  void publish_map_if_due() {
    const MapParams& p = map_stage_params();
    if (!p.enabled) return;
    const auto now = Clock::now();
    const bool changed = map_stage.map().revision() != published_revision;
    if (!changed && now < next_map_publish) return;
    map_messages::fill_glass_map(map_stage.map(), last_frame_stamp_ns, ++map_seq, glass_map);
    if (publish_inline) {
      map_writer->write(glass_map);
    } else {
      {
        std::lock_guard<std::mutex> lock(out_mutex);
        std::swap(map_slot, glass_map);
        map_full = true;
      }
      out_wake.notify_one();
    }
    published_revision = map_stage.map().revision();
    next_map_publish = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(p.publish_period_s));
  }

  DiagnosticsSnapshot snapshot() {
    std::lock_guard<std::mutex> lock(mutex);
    DiagnosticsSnapshot s = stats;
    s.deadline_misses = deadline_misses.load();
    const unsigned long long lost = depth_reader ? depth_reader->lost() : ros2_inputs ? ros2_inputs->depth_lost() : 0;
    if (lost > 0) s.dropped["lost_in_transport"] = lost;
    // What Fast DDS reports per reader of this node (sample lost / rejected status); the writers'
    // remote readers report their own loss (echo, record), Fast DDS 2.9 does not tell the writer.
    auto reader_status = [&s](const char* name, unsigned long long lost_count, unsigned long long rejected_count) {
      if (lost_count > 0) s.readers[std::string(name) + ".sample_lost"] = lost_count;
      if (rejected_count > 0) s.readers[std::string(name) + ".sample_rejected"] = rejected_count;
    };
    if (depth_reader) reader_status("depth", depth_reader->lost(), depth_reader->rejected());
    if (ros2_inputs) {
      reader_status("depth", ros2_inputs->depth_lost(), ros2_inputs->depth_rejected());
      // The wire's depth/amplitude pairing by stamp (docs/ros2.md, "The amplitude image").
      const std::pair<const char*, uint64_t> pairing[] = {{"amplitude.paired", ros2_inputs->amplitude_paired()},
                                                          {"amplitude.missing", ros2_inputs->amplitude_missing()},
                                                          {"amplitude.unmatched", ros2_inputs->amplitude_unmatched()}};
      for (const auto& [name, count] : pairing) {
        if (count > 0) s.readers[name] = count;
      }
    }
    if (range_reader) reader_status("range", range_reader->lost(), range_reader->rejected());
    reader_status("parameter_request", services->requests_lost(), services->requests_rejected());
    s.fused_readers = (fused_writer ? fused_writer->matched() : 0) + (ros2_outputs ? ros2_outputs->fused_readers() : 0);
    s.remote_readers = compressed_writer ? compressed_writer->matched() : 0;
    s.processing_p50_ms = latencies.quantile(0.5);
    s.processing_p99_ms = latencies.quantile(0.99);
    return s;
  }

  void publish_diagnostics() {
    const DiagnosticsSnapshot s = snapshot();
    msg::Diagnostics d;
    d.frames_in(s.frames_in);
    d.frames_out(s.frames_out);
    d.dropped(to_counters(s.dropped));
    d.rejected(to_counters(s.rejected));
    d.conditions(to_counters(s.conditions));
    d.sonar_age(s.sonar_age_s < 0 ? std::nanf("") : static_cast<float>(s.sonar_age_s));
    d.deadline_misses(s.deadline_misses);
    d.processing_p50_ms(static_cast<float>(s.processing_p50_ms));
    d.processing_p99_ms(static_cast<float>(s.processing_p99_ms));
    Counters link = s.readers;
    link["fused_readers"] = static_cast<uint64_t>(s.fused_readers);
    link["remote_readers"] = static_cast<uint64_t>(s.remote_readers);
    link["remote_out"] = s.remote_out;
    link["remote_bytes"] = s.remote_bytes;
    d.link(to_counters(link));
    services->write_diagnostics(d);
  }

  // --- Parameter service (on the worker thread, so a SET lands between two frames). ---

  // Throws ParameterError and then changes nothing.
  std::vector<std::pair<std::string, ParameterValue>> set(const std::vector<ParameterAssignment>& batch) {
    const NodeParameters before = copy_parameters();
    // map.prior_file is read-only (refused here unread): the prior map is loaded at start only.
    NodeParameters after = apply_node_parameters(before, batch, ReadOnly::kRefuse);
    pipeline.set_parameters(after.pipeline);  // validated already; throws nothing new
    map_stage.set_parameters(after.pipeline.map);  // map.reset true clears the map here
    after.pipeline.map.reset = false;
    {
      std::lock_guard<std::mutex> lock(params_mutex);
      params = after;
    }
    remote_every_nth.store(after.component.remote_every_nth);
    std::vector<std::pair<std::string, ParameterValue>> changed;
    for (const auto& name : changed_parameters(before, after)) changed.emplace_back(name, get_node_parameter(after, name));
    return changed;
  }

  NodeParameters copy_parameters() const {
    std::lock_guard<std::mutex> lock(params_mutex);
    return params;
  }

  const std::string fqn;
  const std::string ns;

  mutable std::mutex params_mutex;
  NodeParameters params;  // the accepted set; the pipeline holds the same pipeline part
  Pipeline pipeline;      // worker thread only
  MapStage map_stage;     // worker thread only

  std::optional<ProcessParticipant> process_participant;  // the caller's or its own
  dds::Participant* participant = nullptr;
  std::unique_ptr<FusedWriter> fused_writer;
  std::unique_ptr<CompressedWriter> compressed_writer;
  std::unique_ptr<ProcessServices> services;  // diagnostics and the parameter service
  std::unique_ptr<MapWriter> map_writer;
  std::unique_ptr<PoseReader> pose_reader;
  std::unique_ptr<RangeReader> range_reader;
  std::unique_ptr<DepthReader> depth_reader;
  std::unique_ptr<Ros2Inputs> ros2_inputs;    // the ROS 2 wire, instead of the readers above
  std::unique_ptr<Ros2Outputs> ros2_outputs;  // beside fused_writer

  std::mutex mutex;  // guards everything below up to `deadline_misses`
  SonarHistory sonar{64};
  PoseHistory poses{256};
  DiagnosticsSnapshot stats;  // counters and sonar age; misses, loss and quantiles are filled in by snapshot()
  LatencyWindow latencies{256};

  std::atomic<uint64_t> deadline_misses{0};
  msg::FusedDepth fused;          // worker thread only: reused, so its buffers are too
  uint64_t map_seq = 0;
  msg::GlassMap glass_map;                     // worker thread only
  uint64_t published_revision = ~uint64_t{0};  // none yet: the first frame publishes
  Clock::time_point next_map_publish{};
  int64_t last_frame_stamp_ns = 0;
  std::atomic<int64_t> remote_every_nth{1};
  bool publish_inline = false;    // GlassFusionOptions::publisher_thread off: the worker writes

  std::mutex out_mutex;           // the one-slot hand-off from the worker to the publisher
  std::condition_variable out_wake;
  bool out_full = false, out_stopping = false;
  msg::GlassMap map_slot;         // the map's one-slot hand-off, beside the frame's
  msg::GlassMap map_sending;      // publisher thread only
  bool map_full = false;
  msg::FusedDepth out_slot;
  msg::FusedDepth sending;        // publisher thread only (or the worker when publishing inline)
  msg::CompressedFusedDepth compressed;
  msg_conversion::FusedCompressor compressor;
  uint64_t compressed_seq = 0, remote_frames = 0;
  std::thread publisher;
  std::unique_ptr<ProcessWorker<msg::DepthFrame>> worker;  // last: its thread uses everything above
};

GlassFusionComponent::GlassFusionComponent(const GlassFusionOptions& options) {
  fqn_ = fully_qualified_node_name(options.node_namespace, options.node_name);
  if (options.opencv_threads >= 0) cv::setNumThreads(options.opencv_threads);
  impl_ = std::make_unique<Impl>(options, fqn_);
}

GlassFusionComponent::~GlassFusionComponent() = default;

std::string GlassFusionComponent::topic(const std::string& name) const { return impl_->topic(name); }

NodeParameters GlassFusionComponent::parameters() const { return impl_->copy_parameters(); }

DiagnosticsSnapshot GlassFusionComponent::diagnostics() const { return impl_->snapshot(); }

bool GlassFusionComponent::wait_for_peers(int depth_writers, int fused_readers, int timeout_ms) const {
  const auto timeout = std::chrono::milliseconds(timeout_ms);
  if (impl_->ros2_inputs) {
    return impl_->ros2_inputs->wait_for_depth_writers(depth_writers, timeout) &&
           impl_->ros2_outputs->wait_for_readers(fused_readers, timeout);
  }
  return impl_->depth_reader->wait_for_writers(depth_writers, timeout) &&
         impl_->fused_writer->wait_for_readers(fused_readers, timeout);
}

}  // namespace glassfuse
