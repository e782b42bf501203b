#include "glassfuse/components/ros2_wire.hpp"

#include <pthread.h>

#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "geometry_msgs_PoseStampedPubSubTypes.h"
#include "glassfuse/components/amplitude_pairing.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/ros/glassfuse_messages.hpp"
#include "glassfuse_msgs_GlassDetectionsPubSubTypes.h"
#include "sensor_msgs_CameraInfoPubSubTypes.h"
#include "sensor_msgs_ImagePubSubTypes.h"
#include "sensor_msgs_RangePubSubTypes.h"

namespace glassfuse {

namespace {

using Ros2ImageReader = dds::Reader<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType>;
using Ros2CameraInfoReader = dds::Reader<sensor_msgs::msg::CameraInfo, sensor_msgs::msg::CameraInfoPubSubType>;
using Ros2RangeReader = dds::Reader<sensor_msgs::msg::Range, sensor_msgs::msg::RangePubSubType>;
using Ros2PoseReader = dds::Reader<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>;
using Ros2ImageWriter = dds::Writer<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType>;
using Ros2DetectionsWriter = dds::Writer<glassfuse_msgs::msg::GlassDetections, glassfuse_msgs::msg::GlassDetectionsPubSubType>;

}  // namespace

struct Ros2Inputs::Impl {
  Impl(dds::Participant& participant, const ros::Ros2Topics& topics, const std::string& ns, Ros2InputCallbacks cb,
       std::chrono::nanoseconds amplitude_wait)
      : callbacks(std::move(cb)), pairing(amplitude_wait) {
    // CameraInfo first: an image is only a frame once its intrinsics are known.
    camera_info = std::make_unique<Ros2CameraInfoReader>(
        participant, ros::ros2_dds_topic(topics.camera_info, ns), "ros2_sensor_reader",
        [this](sensor_msgs::msg::CameraInfo&& info) { on_camera_info(info); });
    range = std::make_unique<Ros2RangeReader>(participant, ros::ros2_dds_topic(topics.range, ns), "ros2_sensor_reader",
                                          [this](sensor_msgs::msg::Range&& r) {
                                            callbacks.range(ros::range_from(r, ++range_seq));
                                          });
    pose = std::make_unique<Ros2PoseReader>(participant, ros::ros2_dds_topic(topics.pose, ns), "ros2_sensor_reader",
                                        [this](geometry_msgs::msg::PoseStamped&& p) {
                                          callbacks.pose(ros::pose_from(p, ++pose_seq));
                                        });
    if (!topics.amplitude.empty()) {
      amplitude = std::make_unique<Ros2ImageReader>(
          participant, ros::ros2_dds_topic(topics.amplitude, ns), "ros2_sensor_reader",
          [this](sensor_msgs::msg::Image&& image) { on_amplitude(image); });
    }
    depth = std::make_unique<Ros2ImageReader>(participant, ros::ros2_dds_topic(topics.depth, ns), "ros2_sensor_reader",
                                          [this](sensor_msgs::msg::Image&& image) { on_image(image); });
    // The pairing's timer, last (nothing can throw after it): hands on a frame whose amplitude did
    // not come within the wait.
    if (amplitude) {
      timer = std::thread([this] {
        pthread_setname_np(pthread_self(), "gf_amplitude");  // named like the node's other threads
        expire_loop();
      });
    }
  }

  void stop_timer() {
    {
      std::lock_guard<std::mutex> lock(pairing_mutex);
      stopping = true;
    }
    timer_wake.notify_all();
    if (timer.joinable()) timer.join();
  }

  void expire_loop() {
    std::unique_lock<std::mutex> lock(pairing_mutex);
    while (!stopping) {
      const auto deadline = pairing.expire(AmplitudePairing::Clock::now(), deliver);
      if (deadline) {
        timer_wake.wait_until(lock, *deadline);
      } else {
        timer_wake.wait(lock);
      }
    }
  }

  // Refused here unless it can be the amplitude of an image of the CameraInfo's size; its encoding
  // and step are checked against the depth by the node (message_conversion).
  void on_amplitude(sensor_msgs::msg::Image& image) {
    std::optional<Camera> camera;
    {
      std::lock_guard<std::mutex> lock(camera_mutex);
      camera = latest_camera;
    }
    const uint64_t most = camera ? uint64_t{camera->width} * camera->height * 4 : 0;  // 2 B/pixel, step slack
    if (!camera || image.width() != camera->width || image.height() != camera->height || image.data().size() > most) {
      std::vector<uint8_t>().swap(image.data());
      callbacks.amplitude_rejected("amplitude_size_mismatch");
      return;
    }
    std::lock_guard<std::mutex> lock(pairing_mutex);
    pairing.amplitude(image, deliver);
  }

  // Read once per CameraInfo, not per image: a driver sends the same one with every frame.
  void on_camera_info(const sensor_msgs::msg::CameraInfo& info) {
    Camera camera{info.width(), info.height(), std::nullopt};
    try {
      camera.intrinsics = ros::intrinsics_of(info);
    } catch (const ros::MessageError&) {
      // kept as invalid: the images it describes are refused and counted
    }
    std::lock_guard<std::mutex> lock(camera_mutex);
    latest_camera = camera;
  }

  void on_image(sensor_msgs::msg::Image& image) {
    if (callbacks.too_large(image.width(), image.height(), image.data().size())) {
      std::vector<uint8_t>().swap(image.data());  // the reader's sample: its capacity would stay
      return;
    }
    std::optional<Camera> camera;
    {
      std::lock_guard<std::mutex> lock(camera_mutex);
      camera = latest_camera;
    }
    if (!camera) {
      callbacks.frame_rejected("no_camera_info");
      return;
    }
    if (camera->width != image.width() || camera->height != image.height()) {
      callbacks.frame_rejected("camera_info_size");
      return;
    }
    if (!camera->intrinsics) {
      callbacks.frame_rejected("camera_info_uncalibrated");
      return;
    }
    ros::depth_frame_from(image, *camera->intrinsics, frame_seq++, frame);
    if (!amplitude) {
      callbacks.frame(frame);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(pairing_mutex);
      pairing.depth(frame, amplitude->matched() > 0, AmplitudePairing::Clock::now(), deliver);
    }
    timer_wake.notify_all();  // a frame may be held now: the timer takes its deadline
  }

  struct Camera {
    uint32_t width = 0, height = 0;
    std::optional<CameraIntrinsics> intrinsics;  // none: K uncalibrated
  };

  Ros2InputCallbacks callbacks;
  std::mutex camera_mutex;
  std::optional<Camera> latest_camera;
  msg::DepthFrame frame;  // depth listener only; swapped into the component's slot, so buffers cycle
  uint64_t frame_seq = 0, range_seq = 0, pose_seq = 0;
  mutable std::mutex pairing_mutex;  // the pairing is fed by two listeners and the timer
  std::condition_variable timer_wake;
  bool stopping = false;
  AmplitudePairing pairing;
  const AmplitudePairing::Deliver deliver = [this](msg::DepthFrame& f) { callbacks.frame(f); };
  std::thread timer;
  std::unique_ptr<Ros2ImageReader> amplitude;
  std::unique_ptr<Ros2CameraInfoReader> camera_info;
  std::unique_ptr<Ros2RangeReader> range;
  std::unique_ptr<Ros2PoseReader> pose;
  std::unique_ptr<Ros2ImageReader> depth;
};

Ros2Inputs::Ros2Inputs(dds::Participant& participant, const ros::Ros2Topics& topics, const std::string& node_namespace,
                       Ros2InputCallbacks callbacks, std::chrono::nanoseconds amplitude_wait)
    : impl_(std::make_unique<Impl>(participant, topics, node_namespace, std::move(callbacks), amplitude_wait)) {}

Ros2Inputs::~Ros2Inputs() {
  // The depth reader first: its callback reads the camera info. Then the pairing's other feeders.
  impl_->depth.reset();
  impl_->amplitude.reset();
  impl_->stop_timer();
  impl_->pose.reset();
  impl_->range.reset();
  impl_->camera_info.reset();
}

bool Ros2Inputs::wait_for_depth_writers(int count, std::chrono::milliseconds timeout) const {
  return impl_->depth->wait_for_writers(count, timeout);
}
unsigned long long Ros2Inputs::depth_lost() const { return impl_->depth->lost(); }
unsigned long long Ros2Inputs::depth_rejected() const { return impl_->depth->rejected(); }

uint64_t Ros2Inputs::amplitude_paired() const {
  std::lock_guard<std::mutex> lock(impl_->pairing_mutex);
  return impl_->pairing.counts().paired;
}
uint64_t Ros2Inputs::amplitude_missing() const {
  std::lock_guard<std::mutex> lock(impl_->pairing_mutex);
  return impl_->pairing.counts().missing;
}
uint64_t Ros2Inputs::amplitude_unmatched() const {
  std::lock_guard<std::mutex> lock(impl_->pairing_mutex);
  return impl_->pairing.counts().unmatched;
}
bool Ros2Inputs::wait_for_amplitude_writers(int count, std::chrono::milliseconds timeout) const {
  return impl_->amplitude && impl_->amplitude->wait_for_writers(count, timeout);
}

struct Ros2Outputs::Impl {
  Impl(dds::Participant& participant, const ros::Ros2Topics& topics, const std::string& ns)
      : fused(participant, ros::ros2_dds_topic(topics.fused, ns), "ros2_output_writer"),
        mask(participant, ros::ros2_dds_topic(topics.mask, ns), "ros2_output_writer"),
        detections(participant, ros::ros2_dds_topic(topics.detections, ns), "ros2_output_writer") {}
  Ros2ImageWriter fused;
  Ros2ImageWriter mask;
  Ros2DetectionsWriter detections;
  // Publisher thread only: kept, so their buffers are reused frame after frame.
  sensor_msgs::msg::Image fused_message, mask_message;
  glassfuse_msgs::msg::GlassDetections detections_message;
};

Ros2Outputs::Ros2Outputs(dds::Participant& participant, const ros::Ros2Topics& topics, const std::string& node_namespace)
    : impl_(std::make_unique<Impl>(participant, topics, node_namespace)) {}

Ros2Outputs::~Ros2Outputs() = default;

bool Ros2Outputs::write(const msg::FusedDepth& fused) {
  // Detections last: a subscriber joining the three topics completes a frame when they arrive.
  Impl& w = *impl_;
  ros::fill_fused_depth_image(fused, w.fused_message);
  ros::fill_glass_mask_image(fused, w.mask_message);
  ros::fill_detections(fused, w.detections_message);
  const bool depth_ok = w.fused.write(w.fused_message);
  const bool mask_ok = w.mask.write(w.mask_message);
  const bool detections_ok = w.detections.write(w.detections_message);
  return depth_ok && mask_ok && detections_ok;
}

int Ros2Outputs::fused_readers() const { return impl_->fused.matched(); }

bool Ros2Outputs::wait_for_readers(int count, std::chrono::milliseconds timeout) const {
  return impl_->fused.wait_for_readers(count, timeout);
}

}  // namespace glassfuse
