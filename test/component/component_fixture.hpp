#pragma once
// A GlassFusionComponent on loopback DDS, and the peers a test drives it with: depth and range
// writers, reliable FusedDepth / Diagnostics / ParameterEvent readers, a parameter client.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "DepthFramePubSubTypes.h"
#include "DiagnosticsPubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "ParameterPubSubTypes.h"
#include "RangePubSubTypes.h"
#include "core/synthetic.hpp"
#include "dds/loopback.hpp"
#include "glassfuse/components/glass_fusion_component.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/parameter_client.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"

namespace glassfuse::test {

using namespace std::chrono_literals;

inline const cv::Rect kTestPane{200, 140, 240, 200};

// Wall at 2 m, an empty pane, a speckle at the pane's depth (detected from the second frame on).
inline cv::Mat pane_frame_mm(float depth_m = 2.0f) {
  cv::Mat depth = framed_pane(kTestPane, depth_m);
  draw_speckle(depth, {330.f, 230.f}, 16.f, depth_m, 5.f);
  return to_millimetres(depth);
}

inline msg::DepthFrame depth_message(const cv::Mat& depth, int64_t stamp_ns, uint64_t seq) {
  msg::DepthFrame m;
  msg_conversion::fill_depth_frame(depth, vga_intrinsics(), stamp_ns, seq, "tof", m);
  return m;
}

// The glass mask of a FusedDepth message, as an image of its own.
inline cv::Mat mask_of(const msg::FusedDepth& f) {
  return cv::Mat(static_cast<int>(f.height()), static_cast<int>(f.width()), CV_8UC1,
                 const_cast<uint8_t*>(f.glass_mask().data())).clone();
}

inline msg::Range range_message(float range_m, int64_t stamp_ns) {
  msg::Range r;
  r.header().stamp(msg_conversion::to_time(stamp_ns));
  r.min_range(0.15f);
  r.max_range(6.45f);
  r.field_of_view(0.35f);
  r.range(range_m);
  return r;
}

inline uint64_t count_of(const Counters& c, const std::string& key) {
  const auto it = c.find(key);
  return it == c.end() ? 0 : it->second;
}

class ComponentTest : public ::testing::Test {
 protected:
  // Each test names its own domain, so tests never see each other's traffic.
  void start(int domain, std::vector<ParameterAssignment> overrides = {}) {
    options_ = loopback_options(domain);
    GlassFusionOptions node_options;
    node_options.transport = options_;
    node_options.transport.name = "node_under_test";
    node_options.overrides = std::move(overrides);
    node = std::make_unique<GlassFusionComponent>(node_options);
    peer = std::make_unique<dds::Participant>(options_);
    const ComponentParameters t = node->parameters().component;
    fused_reader = std::make_unique<dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>>(
        *peer, t.fused_topic, "fused_reader_reliable", [this](msg::FusedDepth&& m) { fused.push(std::move(m)); });
    diagnostics_reader = std::make_unique<dds::Reader<msg::Diagnostics, msg::DiagnosticsPubSubType>>(
        *peer, t.diagnostics_topic, "service_reader", [this](msg::Diagnostics&& m) { diagnostics.push(std::move(m)); });
    event_reader = std::make_unique<dds::Reader<msg::ParameterEvent, msg::ParameterEventPubSubType>>(
        *peer, t.parameter_events_topic, "service_reader", [this](msg::ParameterEvent&& m) { events.push(std::move(m)); });
    depth_writer = std::make_unique<dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType>>(*peer, t.depth_topic, "depth_writer");
    range_writer = std::make_unique<dds::Writer<msg::Range, msg::RangePubSubType>>(*peer, t.range_topic, "range_writer");
    client = std::make_unique<ParameterClient>(*peer, node->fully_qualified_name());
    ASSERT_TRUE(node->wait_for_peers(1, 1, 5000)) << "node did not match its peers";
    ASSERT_TRUE(depth_writer->wait_for_readers(1, 5s));
    ASSERT_TRUE(range_writer->wait_for_readers(1, 5s));
    ASSERT_TRUE(fused_reader->wait_for_writers(1, 5s));
    ASSERT_TRUE(event_reader->wait_for_writers(1, 5s));
    ASSERT_TRUE(client->wait_for_service(5s));
  }

  // Sends a frame, preceded by a sonar reading at the same stamp unless range_m <= 0.
  void send(const cv::Mat& depth, int64_t stamp_ns, uint64_t seq, float range_m = 2.0f) {
    if (range_m > 0) {
      ASSERT_TRUE(range_writer->write(range_message(range_m, stamp_ns)));
    }
    std::this_thread::sleep_for(2ms);  // the reading first, as a sonar at 20 Hz would be
    ASSERT_TRUE(depth_writer->write(depth_message(depth, stamp_ns, seq)));
  }

  // The node's diagnostics once every one of `frames` sent is accounted for (published, or
  // superseded by a newer frame before the pipeline or before the publisher), or when `timeout` has passed.
  DiagnosticsSnapshot wait_until_accounted(uint64_t frames, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    DiagnosticsSnapshot d;
    do {
      std::this_thread::sleep_for(20ms);
      d = node->diagnostics();
    } while (d.frames_out + count_of(d.dropped, "superseded") + count_of(d.dropped, "publish_superseded") < frames &&
             std::chrono::steady_clock::now() < until);
    return d;
  }

  void TearDown() override {
    client.reset();
    depth_writer.reset();
    range_writer.reset();
    fused_reader.reset();
    diagnostics_reader.reset();
    event_reader.reset();
    node.reset();
    peer.reset();
  }

  dds::TransportOptions options_;
  std::unique_ptr<GlassFusionComponent> node;
  std::unique_ptr<dds::Participant> peer;
  Inbox<msg::FusedDepth> fused;
  Inbox<msg::Diagnostics> diagnostics;
  Inbox<msg::ParameterEvent> events;
  std::unique_ptr<dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>> fused_reader;
  std::unique_ptr<dds::Reader<msg::Diagnostics, msg::DiagnosticsPubSubType>> diagnostics_reader;
  std::unique_ptr<dds::Reader<msg::ParameterEvent, msg::ParameterEventPubSubType>> event_reader;
  std::unique_ptr<dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType>> depth_writer;
  std::unique_ptr<dds::Writer<msg::Range, msg::RangePubSubType>> range_writer;
  std::unique_ptr<ParameterClient> client;
};

}  // namespace glassfuse::test
