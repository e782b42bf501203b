// The optional amplitude plane of DepthFrame (issue 25): through the message conversion, over
// loopback DDS into the node, and refused (counted, the frame processed from depth alone) when it
// does not add up. Domains 224 and 225 are these tests' own.
#include <thread>

#include "component_fixture.hpp"
#include "glassfuse/pipeline.hpp"

namespace glassfuse::test {
namespace {

// A ToF amplitude image: a dim scene, and the speckle as the brightest spot, saturated at its centre.
cv::Mat amplitude_image() {
  cv::Mat amplitude(480, 640, CV_16UC1, cv::Scalar(1200));
  cv::circle(amplitude, {330, 230}, 16, cv::Scalar(40000), cv::FILLED);
  cv::circle(amplitude, {330, 230}, 5, cv::Scalar(65535), cv::FILLED);
  amplitude.at<uint16_t>(0, 0) = 7;  // the first pixel apart, so a byte-order or offset slip shows
  return amplitude;
}

TEST(AmplitudeConversion, AFrameWithAmplitudeGivesAViewOnItsPixels) {
  const cv::Mat depth = pane_frame_mm(), amplitude = amplitude_image();
  msg::DepthFrame m;
  msg_conversion::fill_depth_frame(depth, vga_intrinsics(), 5, 1, "tof", m, amplitude);
  EXPECT_EQ(m.amplitude_encoding(), "mono16");
  EXPECT_EQ(m.amplitude_step(), 640u * 2u);
  ASSERT_EQ(m.amplitude().size(), 640u * 480u * 2u);
  EXPECT_EQ(m.amplitude()[0], 7u);  // little-endian
  EXPECT_EQ(m.amplitude()[1], 0u);
  const auto check = msg_conversion::view_depth_frame(m);
  ASSERT_TRUE(check.view);
  EXPECT_EQ(check.amplitude_reason, nullptr);
  ASSERT_EQ(check.view->amplitude.type(), CV_16UC1);
  EXPECT_EQ(cv::countNonZero(check.view->amplitude != amplitude), 0);
  EXPECT_EQ(check.view->amplitude.data, m.amplitude().data()) << "a view on the message, not a copy";

  // Refilled without amplitude (the message is reused), the plane goes.
  msg_conversion::fill_depth_frame(depth, vga_intrinsics(), 6, 2, "tof", m);
  EXPECT_EQ(m.amplitude_encoding(), "");
  EXPECT_EQ(m.amplitude_step(), 0u);
  EXPECT_TRUE(m.amplitude().empty());
  const auto none = msg_conversion::view_depth_frame(m);
  ASSERT_TRUE(none.view);
  EXPECT_TRUE(none.view->amplitude.empty());
  EXPECT_EQ(none.amplitude_reason, nullptr) << "no amplitude is not a fault";

  EXPECT_THROW(msg_conversion::fill_depth_frame(depth, vga_intrinsics(), 7, 3, "tof", m, cv::Mat(240, 320, CV_16UC1)),
               std::invalid_argument);
}

TEST(AmplitudeConversion, AnAmplitudeThatDoesNotAddUpIsRefusedButTheDepthIsKept) {
  const cv::Mat depth = pane_frame_mm(), amplitude = amplitude_image();
  const auto refused = [&](const std::function<void(msg::DepthFrame&)>& spoil) {
    msg::DepthFrame m;
    msg_conversion::fill_depth_frame(depth, vga_intrinsics(), 5, 1, "tof", m, amplitude);
    spoil(m);
    const auto check = msg_conversion::view_depth_frame(m);
    EXPECT_TRUE(check.view) << "the depth is fine";
    EXPECT_TRUE(!check.view || check.view->amplitude.empty());
    EXPECT_NE(check.amplitude_detail.find("depth alone"), std::string::npos) << check.amplitude_detail;
    return std::string(check.amplitude_reason == nullptr ? "" : check.amplitude_reason);
  };
  EXPECT_EQ(refused([](msg::DepthFrame& m) { m.amplitude().resize(1000); }), "amplitude_size_mismatch");
  EXPECT_EQ(refused([](msg::DepthFrame& m) { m.amplitude_step(320 * 2); }), "amplitude_size_mismatch");
  EXPECT_EQ(refused([](msg::DepthFrame& m) { m.amplitude_step(641); }), "amplitude_size_mismatch");
  EXPECT_EQ(refused([](msg::DepthFrame& m) { m.amplitude().clear(); }), "amplitude_size_mismatch");
  EXPECT_EQ(refused([](msg::DepthFrame& m) { m.amplitude_encoding("rgb8"); }), "amplitude_unsupported_encoding");
  EXPECT_EQ(refused([](msg::DepthFrame& m) { m.amplitude_encoding(""); }), "amplitude_unsupported_encoding");
  // A wider step (row padding) is fine, as for depth.
  msg::DepthFrame padded;
  msg_conversion::fill_depth_frame(depth, vga_intrinsics(), 5, 1, "tof", padded);
  padded.amplitude_encoding("16UC1");
  padded.amplitude_step(1296);
  padded.amplitude().assign(480u * 1296u, 0);
  const auto check = msg_conversion::view_depth_frame(padded);
  ASSERT_TRUE(check.view);
  EXPECT_EQ(check.amplitude_reason, nullptr);
  EXPECT_EQ(check.view->amplitude.step[0], 1296u);
}

// An amplitude plane can not smuggle in more bytes than a frame within the size limits could carry:
// the listener refuses it as too_large before the worker copies it, and frees both planes.
TEST(AmplitudeConversion, AnOversizedAmplitudePlaneMakesTheFrameTooLargeAndIsFreed) {
  msg::DepthFrame m;
  msg_conversion::fill_depth_frame(cv::Mat(240, 320, CV_16UC1, cv::Scalar(1500)), vga_intrinsics(), 5, 1, "tof", m);
  EXPECT_FALSE(msg_conversion::exceeds_size_limit(m, 640, 480));
  m.amplitude_encoding("mono16");
  m.amplitude_step(640);
  m.amplitude().assign(640u * 480u * 4u + 2u, 0);
  EXPECT_TRUE(msg_conversion::exceeds_size_limit(m, 640, 480));
  msg_conversion::release_buffers(m);
  EXPECT_EQ(m.amplitude().capacity(), 0u);
  EXPECT_EQ(m.data().capacity(), 0u);
}

TEST_F(ComponentTest, AmplitudeCrossesLoopbackDdsWithTheFrameAndReachesTheNode) {
  start(224);
  // A second subscriber of the node's input, to see the bytes as they crossed.
  Inbox<msg::DepthFrame> seen;
  dds::Reader<msg::DepthFrame, msg::DepthFramePubSubType> tap(*peer, node->parameters().component.depth_topic,
                                                              "depth_reader", [&](msg::DepthFrame&& m) { seen.push(std::move(m)); });
  ASSERT_TRUE(depth_writer->wait_for_readers(2, 5s));
  const cv::Mat depth = pane_frame_mm(), amplitude = amplitude_image();
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(range_writer->write(range_message(2.0f, i * kFramePeriodNs)));
    std::this_thread::sleep_for(2ms);
    msg::DepthFrame m;
    msg_conversion::fill_depth_frame(depth, vga_intrinsics(), i * kFramePeriodNs, i, "tof", m,
                                     i == 1 ? cv::Mat() : amplitude);  // the middle one has none
    ASSERT_TRUE(depth_writer->write(m));
    ASSERT_EQ(fused.wait_for(i + 1, 3s), static_cast<size_t>(i + 1));
  }
  ASSERT_EQ(seen.wait_for(3, 3s), 3u);
  const auto frames = seen.messages();
  const auto view = msg_conversion::view_depth_frame(frames[0]);
  ASSERT_TRUE(view.view);
  EXPECT_EQ(cv::countNonZero(view.view->amplitude != amplitude), 0);
  EXPECT_TRUE(frames[1].amplitude().empty());
  EXPECT_EQ(frames[1].amplitude_encoding(), "");
  const auto d = wait_until_accounted(3, 2s);
  EXPECT_EQ(d.frames_out, 3u);
  EXPECT_EQ(count_of(d.conditions, "amplitude_received"), 2u);
  EXPECT_TRUE(d.rejected.empty());
}

TEST_F(ComponentTest, AmplitudeOfTheWrongSizeOrEncodingIsCountedAndTheFrameProcessedFromDepthAlone) {
  start(225);
  const cv::Mat depth = pane_frame_mm(), amplitude = amplitude_image();
  Pipeline offline;  // what the node must give: these frames from depth alone
  for (int i = 0; i < 3; ++i) {
    const int64_t stamp = i * kFramePeriodNs;
    ASSERT_TRUE(range_writer->write(range_message(2.0f, stamp)));
    std::this_thread::sleep_for(2ms);
    msg::DepthFrame m;
    msg_conversion::fill_depth_frame(depth, vga_intrinsics(), stamp, i, "tof", m, amplitude);
    if (i == 0) m.amplitude().resize(m.amplitude().size() / 2);  // half an image
    if (i == 1) m.amplitude_step(320 * 2);                         // the step of a QVGA image
    if (i == 2) m.amplitude_encoding("32FC1");
    ASSERT_TRUE(depth_writer->write(m));
    ASSERT_EQ(fused.wait_for(i + 1, 3s), static_cast<size_t>(i + 1)) << "frame " << i << " was dropped";
    const auto& expected = offline.process(frame_of(depth, stamp), sonar_at(2.0, stamp));
    const msg::FusedDepth online = fused.messages().back();
    EXPECT_EQ(online.header().seq(), static_cast<uint64_t>(i));
    EXPECT_EQ(cv::countNonZero(mask_of(online) != expected.mask), 0) << "frame " << i;
    EXPECT_EQ(online.detections().size(), expected.detections.size()) << "frame " << i;
  }
  EXPECT_GT(cv::countNonZero(mask_of(fused.messages().back())), 40000) << "glass found from depth alone";
  const auto d = wait_until_accounted(3, 2s);
  EXPECT_EQ(d.frames_in, 3u);
  EXPECT_EQ(d.frames_out, 3u);
  EXPECT_EQ(count_of(d.rejected, "amplitude_size_mismatch"), 2u);
  EXPECT_EQ(count_of(d.rejected, "amplitude_unsupported_encoding"), 1u);
  EXPECT_EQ(count_of(d.rejected, "size_mismatch"), 0u) << "the depth itself was fine";
  EXPECT_EQ(count_of(d.conditions, "amplitude_received"), 0u);
}

}  // namespace
}  // namespace glassfuse::test
