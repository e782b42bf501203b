// In-process round trips of every IDL type over loopback-only participants with the shipped QoS.
#include <cmath>
#include <cstring>
#include <random>

#include "DepthFrame.h"
#include "DepthFramePubSubTypes.h"
#include "Diagnostics.h"
#include "DiagnosticsPubSubTypes.h"
#include "FusedDepth.h"
#include "FusedDepthPubSubTypes.h"
#include "Parameter.h"
#include "ParameterPubSubTypes.h"
#include "Range.h"
#include "RangePubSubTypes.h"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "loopback.hpp"

namespace glassfuse::test {
namespace {

using namespace std::chrono_literals;
namespace msg = glassfuse::msg;

// Writes `message` from one participant and returns what a second participant received.
template <class Message, class PubSubType>
Message round_trip(int domain, const Message& message, const std::string& writer_profile,
                   const std::string& reader_profile) {
  dds::Participant sender(loopback_options(domain));
  dds::Participant receiver(loopback_options(domain));
  Inbox<Message> inbox;
  dds::Reader<Message, PubSubType> reader(receiver, "rt_topic", reader_profile,
                                          [&](Message&& m) { inbox.push(std::move(m)); });
  dds::Writer<Message, PubSubType> writer(sender, "rt_topic", writer_profile);
  // Both ends must have matched: a best-effort sample written before the reader knows the
  // writer is legitimately dropped.
  EXPECT_TRUE(writer.wait_for_readers(1, 5s)) << "writer saw no reader within 5 s";
  EXPECT_TRUE(reader.wait_for_writers(1, 5s)) << "reader saw no writer within 5 s";
  EXPECT_TRUE(writer.write(message));
  EXPECT_EQ(inbox.wait_for(1, 5s), 1u) << "nothing arrived within 5 s";
  auto received = inbox.messages();
  return received.empty() ? Message() : received.front();
}

msg::DepthFrame make_frame(const std::string& encoding, uint64_t seq, uint32_t seed) {
  msg::DepthFrame frame;
  frame.header().stamp().sec(1700000000);
  frame.header().stamp().nanosec(123456789);
  frame.header().frame_id("tof_optical");
  frame.header().seq(seq);
  frame.width(640);
  frame.height(480);
  frame.encoding(encoding);
  const uint32_t bytes_per_pixel = encoding == "16UC1" ? 2 : 4;
  frame.step(640 * bytes_per_pixel);
  frame.fx(602.f);
  frame.fy(593.f);
  frame.cx(319.5f);
  frame.cy(239.5f);
  std::vector<uint8_t> data(static_cast<size_t>(frame.step()) * 480);
  std::mt19937 random(seed);
  for (auto& byte : data) byte = static_cast<uint8_t>(random());
  frame.data(std::move(data));
  return frame;
}

TEST(DdsRoundTrip, DepthFrame16UC1FullFrameIsByteIdentical) {
  const auto sent = make_frame("16UC1", 7, 1);
  ASSERT_EQ(sent.data().size(), 614400u);
  const auto got = round_trip<msg::DepthFrame, msg::DepthFramePubSubType>(61, sent, "depth_writer", "depth_reader");
  EXPECT_EQ(got.encoding(), "16UC1");
  EXPECT_EQ(got.width(), 640u);
  EXPECT_EQ(got.height(), 480u);
  EXPECT_EQ(got.step(), 1280u);
  EXPECT_EQ(got.header().seq(), 7u);
  EXPECT_EQ(got.header().frame_id(), "tof_optical");
  EXPECT_EQ(got.header().stamp().nanosec(), 123456789u);
  EXPECT_FLOAT_EQ(got.fx(), 602.f);
  EXPECT_FLOAT_EQ(got.cy(), 239.5f);
  ASSERT_EQ(got.data().size(), sent.data().size());
  EXPECT_EQ(std::memcmp(got.data().data(), sent.data().data(), sent.data().size()), 0);
}

TEST(DdsRoundTrip, DepthFrame32FC1FullFrameIsByteIdentical) {
  const auto sent = make_frame("32FC1", 8, 2);
  ASSERT_EQ(sent.data().size(), 1228800u);
  const auto got = round_trip<msg::DepthFrame, msg::DepthFramePubSubType>(62, sent, "depth_writer", "depth_reader");
  EXPECT_EQ(got.encoding(), "32FC1");
  EXPECT_EQ(got.step(), 2560u);
  ASSERT_EQ(got.data().size(), sent.data().size());
  EXPECT_EQ(std::memcmp(got.data().data(), sent.data().data(), sent.data().size()), 0);
}

TEST(DdsRoundTrip, Range) {
  msg::Range sent;
  sent.header().seq(3);
  sent.header().frame_id("sonar");
  sent.field_of_view(0.6f);
  sent.min_range(0.15f);
  sent.max_range(5.0f);
  sent.range(1.2446f);
  const auto got = round_trip<msg::Range, msg::RangePubSubType>(63, sent, "range_writer", "range_reader");
  EXPECT_EQ(got.header().seq(), 3u);
  EXPECT_EQ(got.header().frame_id(), "sonar");
  EXPECT_FLOAT_EQ(got.field_of_view(), 0.6f);
  EXPECT_FLOAT_EQ(got.min_range(), 0.15f);
  EXPECT_FLOAT_EQ(got.max_range(), 5.0f);
  EXPECT_FLOAT_EQ(got.range(), 1.2446f);
}

TEST(DdsRoundTrip, FusedDepthWithDetections) {
  msg::FusedDepth sent;
  sent.header().seq(42);
  sent.width(640);
  sent.height(480);
  sent.encoding("16UC1");
  sent.step(1280);
  sent.depth(std::vector<uint8_t>(614400, 0x5a));
  std::vector<uint8_t> mask(307200, 0);
  std::fill(mask.begin() + 1000, mask.begin() + 5000, 255);
  sent.glass_mask(mask);
  msg::GlassDetection detection;
  detection.u(321.5f);
  detection.v(240.25f);
  detection.depth(1.5f);
  detection.normal({0.1f, -0.05f, -0.99f});
  detection.plane_offset(-1.49f);
  detection.track_id(9);
  detection.hits(3);
  detection.region().x_offset(100);
  detection.region().y_offset(50);
  detection.region().width(400);
  detection.region().height(300);
  sent.detections().push_back(detection);
  sent.sonar_used(true);
  sent.sonar_range(1.52f);
  sent.processing_us(812);
  const auto got = round_trip<msg::FusedDepth, msg::FusedDepthPubSubType>(64, sent, "fused_writer", "fused_reader_reliable");
  EXPECT_EQ(got.header().seq(), 42u);
  EXPECT_EQ(got.depth(), sent.depth());
  EXPECT_EQ(got.glass_mask(), mask);
  ASSERT_EQ(got.detections().size(), 1u);
  EXPECT_FLOAT_EQ(got.detections()[0].u(), 321.5f);
  EXPECT_FLOAT_EQ(got.detections()[0].normal()[2], -0.99f);
  EXPECT_EQ(got.detections()[0].track_id(), 9u);
  EXPECT_EQ(got.detections()[0].region().height(), 300u);
  EXPECT_TRUE(got.sonar_used());
  EXPECT_FLOAT_EQ(got.sonar_range(), 1.52f);
  EXPECT_EQ(got.processing_us(), 812u);
}

TEST(DdsRoundTrip, FusedDepthReachesABestEffortReaderToo) {
  msg::FusedDepth sent;
  sent.header().seq(5);
  sent.glass_mask(std::vector<uint8_t>(307200, 255));
  const auto got = round_trip<msg::FusedDepth, msg::FusedDepthPubSubType>(65, sent, "fused_writer", "fused_reader");
  EXPECT_EQ(got.header().seq(), 5u);
  EXPECT_EQ(got.glass_mask().size(), 307200u);
}

TEST(DdsRoundTrip, ParameterRequestReplyEventAndDiagnostics) {
  msg::ParameterRequest request;
  request.node("/glassfuse");
  request.request_id(11);
  request.operation(msg::PARAM_SET);
  msg::Parameter parameter;
  parameter.name("circularity.threshold");
  parameter.value().type(msg::PARAMETER_DOUBLE);
  parameter.value().double_value(0.56);
  request.parameters().push_back(parameter);
  const auto got_request = round_trip<msg::ParameterRequest, msg::ParameterRequestPubSubType>(
      66, request, "service_writer", "service_reader");
  EXPECT_EQ(got_request.request_id(), 11u);
  ASSERT_EQ(got_request.parameters().size(), 1u);
  EXPECT_EQ(got_request.parameters()[0].name(), "circularity.threshold");
  EXPECT_DOUBLE_EQ(got_request.parameters()[0].value().double_value(), 0.56);

  msg::ParameterReply reply;
  reply.request_id(11);
  reply.successful(false);
  reply.reason("speckle.r_in: 30 must be < speckle.r_out (21)");
  const auto got_reply = round_trip<msg::ParameterReply, msg::ParameterReplyPubSubType>(
      67, reply, "service_writer", "service_reader");
  EXPECT_FALSE(got_reply.successful());
  EXPECT_EQ(got_reply.reason(), reply.reason());

  msg::ParameterEvent event;
  event.node("/glassfuse");
  event.changed().push_back(parameter);
  const auto got_event = round_trip<msg::ParameterEvent, msg::ParameterEventPubSubType>(
      68, event, "service_writer", "service_reader");
  ASSERT_EQ(got_event.changed().size(), 1u);

  msg::Diagnostics diagnostics;
  diagnostics.frames_in(100);
  diagnostics.frames_out(98);
  msg::Counter counter;
  counter.reason("superseded");
  counter.count(2);
  diagnostics.dropped().push_back(counter);
  diagnostics.sonar_age(std::nanf(""));
  const auto got_diagnostics = round_trip<msg::Diagnostics, msg::DiagnosticsPubSubType>(
      69, diagnostics, "service_writer", "service_reader");
  EXPECT_EQ(got_diagnostics.frames_in(), 100u);
  ASSERT_EQ(got_diagnostics.dropped().size(), 1u);
  EXPECT_EQ(got_diagnostics.dropped()[0].reason(), "superseded");
  EXPECT_TRUE(std::isnan(got_diagnostics.sonar_age()));
}

TEST(DdsRoundTrip, TenHertzBurstOfTwentyFramesAllArrive) {
  dds::Participant sender(loopback_options(70));
  dds::Participant receiver(loopback_options(70));
  Inbox<msg::DepthFrame> inbox;
  dds::Reader<msg::DepthFrame, msg::DepthFramePubSubType> reader(
      receiver, "depth", "depth_reader", [&](msg::DepthFrame&& m) { inbox.push(std::move(m)); });
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> writer(sender, "depth", "depth_writer");
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  ASSERT_TRUE(reader.wait_for_writers(1, 5s));
  auto next = std::chrono::steady_clock::now();
  for (uint64_t seq = 0; seq < 20; ++seq) {
    std::this_thread::sleep_until(next);
    ASSERT_TRUE(writer.write(make_frame("16UC1", seq, static_cast<uint32_t>(seq))));
    next += 100ms;
  }
  ASSERT_EQ(inbox.wait_for(20, 5s), 20u);
  const auto frames = inbox.messages();
  for (uint64_t seq = 0; seq < 20; ++seq) EXPECT_EQ(frames[seq].header().seq(), seq);
}

}  // namespace
}  // namespace glassfuse::test
