#include "glassfuse/dds_tools/fused_subscription.hpp"

#include <cstdio>
#include <set>

#include "CompressedFusedDepthPubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "glassfuse/components/compressed_conversion.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/ros/fused_join.hpp"
#include "glassfuse_msgs_GlassDetectionsPubSubTypes.h"
#include "sensor_msgs_ImagePubSubTypes.h"

namespace glassfuse::dds_tools {

struct FusedSubscription::Impl {
  using RawReader = dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>;
  using CompressedReader = dds::Reader<msg::CompressedFusedDepth, msg::CompressedFusedDepthPubSubType>;
  using ImageReader = dds::Reader<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType>;
  using DetectionsReader = dds::Reader<glassfuse_msgs::msg::GlassDetections, glassfuse_msgs::msg::GlassDetectionsPubSubType>;

  Impl(dds::Participant& participant, const FusedSubscriptionOptions& options, Callback on_frame,
       CompressedCallback on_compressed_message)
      : callback(std::move(on_frame)), compressed_callback(std::move(on_compressed_message)) {
    if (options.ros2) {
      const auto& t = *options.ros2;
      const std::string& ns = options.node_namespace;
      ros2_depth = std::make_unique<ImageReader>(participant, ros::ros2_dds_topic(t.fused, ns), "ros2_output_reader",
                                                 [this](sensor_msgs::msg::Image&& m) { on_part([&] { return join.add_depth(std::move(m)); }, {}); });
      ros2_mask = std::make_unique<ImageReader>(participant, ros::ros2_dds_topic(t.mask, ns), "ros2_output_reader",
                                                [this](sensor_msgs::msg::Image&& m) { on_part([&] { return join.add_mask(std::move(m)); }, {}); });
      // The detections' writer names the run (a second node, a restarted one).
      ros2_detections = std::make_unique<DetectionsReader>(
          participant, ros::ros2_dds_topic(t.detections, ns), "ros2_output_reader",
          [this](glassfuse_msgs::msg::GlassDetections&& m, const std::string& guid, uint64_t) {
            on_part([&] { return join.add_detections(std::move(m)); }, guid);
          });
    } else if (options.compressed) {
      compressed = std::make_unique<CompressedReader>(participant, options.topic, "fused_compressed_reader",
                                                      [this](msg::CompressedFusedDepth&& m, const std::string& guid, uint64_t writer_seq) {
                                                        count_writer(guid, writer_seq);
                                                        on_compressed(m, guid);
                                                      });
    } else {
      raw = std::make_unique<RawReader>(participant, options.topic,
                                        options.reliable ? "fused_reader_reliable" : "fused_reader",
                                        [this](msg::FusedDepth&& m, const std::string& guid, uint64_t writer_seq) {
                                          count_writer(guid, writer_seq);
                                          on_raw(std::move(m), guid);
                                        });
    }
  }

  // The first sample of each DataWriter: its RTPS sequence number less one were written before
  // this reader joined, all of them missed (a recorder started late, the frames before it).
  void count_writer(const std::string& guid, uint64_t writer_seq) {
    std::lock_guard<std::mutex> lock(mutex);
    if (writer_seq > 0 && writers_seen.insert(guid).second) gaps.add_before_first(writer_seq - 1);
  }

  void count(uint64_t seq) {
    std::lock_guard<std::mutex> lock(mutex);
    gaps.add(seq);
  }

  void on_raw(msg::FusedDepth&& m, const std::string& guid) {
    count(m.header().seq());
    const size_t bytes = m.depth().size() + m.glass_mask().size();
    if (callback) callback(std::move(m), bytes, guid);
  }

  void on_compressed(msg::CompressedFusedDepth& m, const std::string& guid) {
    count(m.publish_seq());
    if (compressed_callback) {
      compressed_callback(std::move(m), guid);
      return;
    }
    std::string reason;
    msg::FusedDepth fused;
    if (!decompressor.decompress(m, fused, reason)) {
      std::lock_guard<std::mutex> lock(mutex);
      if (undecodable++ == 0) std::fprintf(stderr, "compressed frame seq %llu refused: %s\n",
                                           static_cast<unsigned long long>(m.header().seq()), reason.c_str());
      return;
    }
    if (callback) callback(std::move(fused), m.depth().size() + m.glass_mask().size(), guid);
  }

  // One part of a ROS 2 frame, from any of the three listeners; the frame goes out when complete.
  template <class Add>
  void on_part(Add&& add, const std::string& guid) {
    std::optional<msg::FusedDepth> fused;
    std::string writer;
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!guid.empty()) ros2_writer = guid;
      const uint64_t mismatched = join.mismatched();
      fused = add();
      if (join.mismatched() > mismatched && undecodable++ == 0) {
        std::fprintf(stderr, "ROS 2 frame refused: %s\n", join.last_error().c_str());
      }
      if (!fused) return;
      gaps.add(fused->header().seq());
      writer = ros2_writer;
    }
    const size_t bytes = fused->depth().size() + fused->glass_mask().size();
    if (callback) callback(std::move(*fused), bytes, writer);
  }

  Callback callback;
  CompressedCallback compressed_callback;  // set: compressed messages go out undecoded
  ros::FusedJoin join;      // under mutex
  std::string ros2_writer;  // under mutex: the detections' writer GUID
  msg_conversion::FusedDecompressor decompressor;  // listener thread only
  mutable std::mutex mutex;
  SeqGapCounter gaps;
  std::set<std::string> writers_seen;  // under mutex
  size_t undecodable = 0;
  // Last: destroyed first, so no callback runs into the members above.
  std::unique_ptr<RawReader> raw;
  std::unique_ptr<CompressedReader> compressed;
  std::unique_ptr<ImageReader> ros2_depth, ros2_mask;
  std::unique_ptr<DetectionsReader> ros2_detections;
};

FusedSubscription::FusedSubscription(dds::Participant& participant, const FusedSubscriptionOptions& options,
                                     Callback on_frame, CompressedCallback on_compressed)
    : impl_(std::make_unique<Impl>(participant, options, std::move(on_frame), std::move(on_compressed))) {}

FusedSubscription::~FusedSubscription() = default;

SeqGapTotals FusedSubscription::loss() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->gaps.totals();
}

SeqGapCounter::Interval FusedSubscription::take_loss_interval() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->gaps.take_interval();
}

size_t FusedSubscription::undecodable() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->undecodable;
}

int64_t FusedSubscription::source_timestamp_ns() const {
  if (impl_->raw) return impl_->raw->source_timestamp_ns();
  return impl_->compressed ? impl_->compressed->source_timestamp_ns() : 0;
}

bool FusedSubscription::wait_for_publisher(std::chrono::milliseconds timeout) const {
  if (impl_->ros2_detections) {
    return impl_->ros2_depth->wait_for_writers(1, timeout) && impl_->ros2_mask->wait_for_writers(1, timeout) &&
           impl_->ros2_detections->wait_for_writers(1, timeout);
  }
  return impl_->raw ? impl_->raw->wait_for_writers(1, timeout) : impl_->compressed->wait_for_writers(1, timeout);
}

}  // namespace glassfuse::dds_tools
