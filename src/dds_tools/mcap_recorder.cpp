#include "glassfuse/dds_tools/mcap_recorder.hpp"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <variant>

#include "DepthFramePubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "DiagnosticsPubSubTypes.h"
#include "GlassMapPubSubTypes.h"
#include "OctomapBinaryPubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "RangePubSubTypes.h"
#include "glassfuse/components/map_messages.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/ros2_wire.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds_tools/fused_subscription.hpp"
#include "glassfuse/dds_tools/scene_conversion.hpp"
#include "glassfuse/ros/dataset_export.hpp"
#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/glassfuse_messages.hpp"

namespace glassfuse::dds_tools {

struct McapRecorder::Impl {
  using Sample = std::variant<msg::DepthFrame, msg::Range, msg::FusedDepth, msg::PoseStamped, msg::GlassMap, msg::OctomapBinary,
                              msg::Diagnostics>;
  struct Received {
    int64_t arrival_ns;
    Sample sample;
  };

  Impl(dds::Participant& participant, const McapRecorderTopics& topics, const std::string& path,
       ros::McapCompression compression, const ros::Ros2Topics& names)
      : mcap(path, compression), names(names), scene_names(ros::scene_names(names)), writer_thread([this] { write_loop(); }) {
    try {
      if (topics.ros2) {
        subscribe_ros2(participant, topics);
        return;
      }
      depth_reader = std::make_unique<dds::Reader<msg::DepthFrame, msg::DepthFramePubSubType>>(
          participant, topics.depth, "depth_reader", [this](msg::DepthFrame&& m) { enqueue(std::move(m)); });
      range_reader = std::make_unique<dds::Reader<msg::Range, msg::RangePubSubType>>(
          participant, topics.range, "range_reader", [this](msg::Range&& m) { enqueue(std::move(m)); });
      fused_reader = std::make_unique<dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>>(
          participant, topics.fused, "fused_reader_reliable", [this](msg::FusedDepth&& m) { enqueue(std::move(m)); });
      if (!topics.pose.empty()) {
        pose_reader = std::make_unique<dds::Reader<msg::PoseStamped, msg::PoseStampedPubSubType>>(
            participant, topics.pose, "pose_reader", [this](msg::PoseStamped&& m) { enqueue(std::move(m)); });
      }
      if (!topics.map.empty()) {
        map_reader = std::make_unique<dds::Reader<msg::GlassMap, msg::GlassMapPubSubType>>(
            participant, topics.map, "map_reader", [this](msg::GlassMap&& m) { enqueue(std::move(m)); });
      }
      if (!topics.diagnostics.empty()) {
        diagnostics_reader = std::make_unique<dds::Reader<msg::Diagnostics, msg::DiagnosticsPubSubType>>(
            participant, topics.diagnostics, "service_reader", [this](msg::Diagnostics&& m) { enqueue(std::move(m)); });
      }
      if (!topics.octomap.empty()) {
        octomap_reader = std::make_unique<dds::Reader<msg::OctomapBinary, msg::OctomapBinaryPubSubType>>(
            participant, topics.octomap, "octomap_reader", [this](msg::OctomapBinary&& m) { enqueue(std::move(m)); });
      }
    } catch (...) {
      close();
      throw;
    }
  }

  // The ROS 2 wire's messages become glassfuse's on arrival, as the node reads them (an image with
  // its CameraInfo, the three outputs joined by stamp), and are written as in the native mode.
  void subscribe_ros2(dds::Participant& participant, const McapRecorderTopics& topics) {
    // The frame is taken, not copied: the wire refills its buffer.
    ros2_inputs = std::make_unique<Ros2Inputs>(
        participant, *topics.ros2, topics.node_namespace,
        Ros2InputCallbacks{[this](msg::DepthFrame& f) { enqueue(std::move(f)); },
                           [this](const msg::Range& r) { enqueue(msg::Range(r)); },
                           [this](const msg::PoseStamped& p) { enqueue(msg::PoseStamped(p)); },
                           [this](const std::string&) { count(images_refused); }});
    FusedSubscriptionOptions source;
    source.ros2 = topics.ros2;
    source.node_namespace = topics.node_namespace;
    ros2_fused = std::make_unique<FusedSubscription>(
        participant, source, [this](msg::FusedDepth&& f, size_t, const std::string&) { enqueue(std::move(f)); });
  }

  // Listener threads: hand over and return; CDR encoding and compression happen on the writer thread.
  template <class M>
  void enqueue(M&& m) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (closing) return;
      queue.push_back({msg_conversion::wall_clock_ns(), Sample(std::move(m))});
    }
    wake.notify_one();
  }

  void write_loop() {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      wake.wait(lock, [this] { return closing || !queue.empty(); });
      if (queue.empty()) break;
      Received r = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      try {
        write(r);
      } catch (const std::exception& e) {
        lock.lock();
        if (error.empty()) error = e.what();  // close() reports it
        continue;
      }
      lock.lock();
    }
  }

  // Every channel is declared with its first message (McapWriter::write(topic, type, ...)): nothing
  // received on a topic, no channel for it.
  void write(const Received& r) {
    const auto log = static_cast<uint64_t>(r.arrival_ns);
    const auto stamp = [](const msg::Header& h) { return static_cast<uint64_t>(msg_conversion::to_nanoseconds(h.stamp())); };
    const auto scene = [&](const scene::SceneMessage& m) {
      mcap.write(m.topic, m.schema_name, log, static_cast<uint64_t>(m.stamp_ns), m.cdr);
    };
    if (const auto* f = std::get_if<msg::DepthFrame>(&r.sample)) {
      follow_camera_frame(f->header());
      mcap.write(names.depth, "sensor_msgs/msg/Image", log, stamp(f->header()), ros::encode_cdr(ros::depth_image_of(*f)));
      mcap.write(names.camera_info, "sensor_msgs/msg/CameraInfo", log, stamp(f->header()), ros::encode_cdr(ros::camera_info_of(*f)));
      if (!names.amplitude.empty() && ros::fill_amplitude_image(*f, amplitude_image)) {
        mcap.write(names.amplitude, "sensor_msgs/msg/Image", log, stamp(f->header()), ros::encode_cdr(amplitude_image));
        count(amplitude_frames);
      }
      count(depth_frames);
    } else if (const auto* s = std::get_if<msg::Range>(&r.sample)) {
      mcap.write(names.range, "sensor_msgs/msg/Range", log, stamp(s->header()), ros::encode_cdr(ros::range_of(*s)));
      scene(scene::sonar_cone_message(static_cast<int64_t>(stamp(s->header())), s->range(), s->field_of_view(),
                                      s->max_range(), scene_names));
      count(ranges);
    } else if (const auto* d = std::get_if<msg::FusedDepth>(&r.sample)) {
      follow_camera_frame(d->header());
      mcap.write(names.fused, "sensor_msgs/msg/Image", log, stamp(d->header()), ros::encode_cdr(ros::fused_depth_image_of(*d)));
      mcap.write(names.mask, "sensor_msgs/msg/Image", log, stamp(d->header()), ros::encode_cdr(ros::glass_mask_image_of(*d)));
      scene(scene::detections_message(scene_detections(*d), scene_names));
      count(fused_frames);
    } else if (const auto* p = std::get_if<msg::PoseStamped>(&r.sample)) {
      // A pose the node would refuse (not finite, quaternion off unit) is counted, not drawn.
      const auto check = map_messages::read_pose(*p);
      if (!check.pose) return count(poses_refused);
      scene(scene::transform_message(*check.pose, scene_names));
      count(poses);
    } else if (const auto* m = std::get_if<msg::GlassMap>(&r.sample)) {
      scene(scene::pane_map_message(scene_panes(*m), msg_conversion::to_nanoseconds(m->header().stamp()), scene_names));
      count(maps);
    } else if (const auto* g = std::get_if<msg::Diagnostics>(&r.sample)) {
      scene(scene::diagnostics_message(scene_diagnostics(*g), msg_conversion::to_nanoseconds(g->header().stamp()), scene_names));
      count(diagnostics);
    } else if (const auto* o = std::get_if<msg::OctomapBinary>(&r.sample)) {
      // The octree as rviz2 reads it, and its occupied voxels as Foxglove draws them; data that does
      // not read as an octree is counted, neither written.
      const std::string data(o->data().begin(), o->data().end());
      std::vector<scene::SceneVoxel> voxels;
      try {
        voxels = scene_voxels(data, o->resolution());
      } catch (const std::invalid_argument&) {
        return count(octomaps_refused);
      }
      const int64_t t = msg_conversion::to_nanoseconds(o->header().stamp());
      scene(scene::octomap_message(data, o->resolution(), t, scene_names));
      scene(scene::occupancy_markers_message(voxels, o->resolution(), t, scene_names));
      count(octomaps);
    }
  }

  // The transform's child frame is the camera's frame as its images name it (CameraInfo's frame_id):
  // a driver's "camera_depth_optical_frame" gets its /tf, not Ros2Topics' default "tof".
  void follow_camera_frame(const msg::Header& h) {
    if (!h.frame_id().empty()) scene_names.camera_frame = h.frame_id();
  }

  void count(size_t& counter) {
    std::lock_guard<std::mutex> lock(mutex);
    ++counter;
  }

  void close() {
    depth_reader.reset();  // no callbacks after these
    range_reader.reset();
    fused_reader.reset();
    pose_reader.reset();
    map_reader.reset();
    octomap_reader.reset();
    diagnostics_reader.reset();
    ros2_inputs.reset();
    ros2_fused.reset();
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (closed) return;
      closing = true;
    }
    wake.notify_one();
    writer_thread.join();
    closed = true;
    mcap.close();
    if (!error.empty()) throw ros::BagError(mcap.path() + ": recording failed: " + error);
  }

  mutable std::mutex mutex;
  std::condition_variable wake;
  std::deque<Received> queue;
  size_t depth_frames = 0, ranges = 0, fused_frames = 0, amplitude_frames = 0, poses = 0, poses_refused = 0, maps = 0, octomaps = 0, octomaps_refused = 0, diagnostics = 0;
  size_t images_refused = 0;  // ROS 2 wire: images without a fitting CameraInfo (not written)
  bool closing = false, closed = false;
  std::string error;  // the first write failure
  ros::McapWriter mcap;  // writer thread only, until close()
  const ros::Ros2Topics names;          // names.amplitude "" = not written
  scene::SceneNames scene_names;           // writer thread only (camera_frame follows the images)
  sensor_msgs::msg::Image amplitude_image;  // writer thread only
  std::thread writer_thread;
  std::unique_ptr<dds::Reader<msg::DepthFrame, msg::DepthFramePubSubType>> depth_reader;
  std::unique_ptr<dds::Reader<msg::Range, msg::RangePubSubType>> range_reader;
  std::unique_ptr<dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>> fused_reader;
  std::unique_ptr<dds::Reader<msg::PoseStamped, msg::PoseStampedPubSubType>> pose_reader;  // topics.pose set
  std::unique_ptr<dds::Reader<msg::GlassMap, msg::GlassMapPubSubType>> map_reader;         // topics.map set
  std::unique_ptr<dds::Reader<msg::OctomapBinary, msg::OctomapBinaryPubSubType>> octomap_reader;  // topics.octomap set
  std::unique_ptr<dds::Reader<msg::Diagnostics, msg::DiagnosticsPubSubType>> diagnostics_reader;  // topics.diagnostics set
  std::unique_ptr<Ros2Inputs> ros2_inputs;          // the ROS 2 wire, instead of the three above
  std::unique_ptr<FusedSubscription> ros2_fused;
};

McapRecorder::McapRecorder(dds::Participant& participant, const McapRecorderTopics& topics, const std::string& path,
                           ros::McapCompression compression, const ros::Ros2Topics& names)
    : impl_(std::make_unique<Impl>(participant, topics, path, compression, names)) {}

McapRecorder::~McapRecorder() {
  try {
    impl_->close();
  } catch (...) {
    // Destructors must not throw; close() explicitly to see the error.
  }
}

bool McapRecorder::wait_for_publishers(std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  const auto left = [&] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
  };
  if (impl_->ros2_inputs) {
    return impl_->ros2_inputs->wait_for_depth_writers(1, left()) && impl_->ros2_fused->wait_for_publisher(left());
  }
  return impl_->depth_reader && impl_->depth_reader->wait_for_writers(1, left()) &&
         impl_->range_reader->wait_for_writers(1, left()) && impl_->fused_reader->wait_for_writers(1, left()) &&
         (!impl_->pose_reader || impl_->pose_reader->wait_for_writers(1, left())) &&
         (!impl_->map_reader || impl_->map_reader->wait_for_writers(1, left())) &&
         (!impl_->octomap_reader || impl_->octomap_reader->wait_for_writers(1, left())) &&
         (!impl_->diagnostics_reader || impl_->diagnostics_reader->wait_for_writers(1, left()));
}

size_t McapRecorder::depth_frames() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->depth_frames;
}
size_t McapRecorder::ranges() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->ranges;
}
size_t McapRecorder::fused_frames() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->fused_frames;
}
size_t McapRecorder::amplitude_frames() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->amplitude_frames;
}
size_t McapRecorder::poses() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->poses;
}
size_t McapRecorder::poses_refused() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->poses_refused;
}
size_t McapRecorder::maps() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->maps;
}
size_t McapRecorder::octomaps() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->octomaps;
}
size_t McapRecorder::octomaps_refused() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->octomaps_refused;
}
size_t McapRecorder::diagnostics() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->diagnostics;
}
size_t McapRecorder::images_refused() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->images_refused;
}
void McapRecorder::close() { impl_->close(); }

}  // namespace glassfuse::dds_tools
