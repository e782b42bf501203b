// Which transport each of the node's streams takes with everything on one host, as onboard: Fast
// DDS's intraprocess delivery is off, so the participants of this process really go through shared
// memory and UDP, and each counts what its UDP transport received. The camera's depth frames reach
// the node and the raw frames the onboard subscriber by shared memory; a UDP-only ground station
// still gets the compressed stream.
#include <cstdio>

#include "component_fixture.hpp"
#include "glassfuse/dds_tools/fused_subscription.hpp"
#include "support/transports_test_main.hpp"

namespace glassfuse::test {
namespace {

TEST(NodeTransports, OnboardStreamsTakeSharedMemoryAndOnlyTheCompressedStreamTakesUdp) {
  constexpr int kDomain = 232;  // Fast DDS's default ports run out above 232
  auto node_udp = std::make_shared<dds::UdpTraffic>();
  GlassFusionOptions options;
  options.transport = loopback_options(kDomain);
  options.transport.name = "node_under_test";
  options.transport.udp_traffic = node_udp;
  GlassFusionComponent node(options);
  const ComponentParameters t = node.parameters().component;

  auto onboard_options = loopback_options(kDomain);  // the camera and sonar drivers, a raw subscriber
  auto onboard_udp = std::make_shared<dds::UdpTraffic>();
  onboard_options.udp_traffic = onboard_udp;
  dds::Participant onboard(onboard_options);
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth(onboard, t.depth_topic, "depth_writer");
  dds::Writer<msg::Range, msg::RangePubSubType> range(onboard, t.range_topic, "range_writer");
  Inbox<msg::FusedDepth> raw;
  dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType> raw_reader(
      onboard, t.fused_topic, "fused_reader_reliable", [&](msg::FusedDepth&& m) { raw.push(std::move(m)); });

  auto ground_options = loopback_options(kDomain, dds::TransportMode::kUdpLoopbackOnly);
  auto ground_udp = std::make_shared<dds::UdpTraffic>();
  ground_options.udp_traffic = ground_udp;
  dds::Participant ground(ground_options);
  Inbox<msg::FusedDepth> decoded;
  std::atomic<uint64_t> compressed_bytes{0};
  dds_tools::FusedSubscription remote(ground, dds_tools::FusedSubscriptionOptions{t.compressed_topic, true, true},
                                      [&](msg::FusedDepth&& f, size_t bytes, const std::string&) {
                                        compressed_bytes.fetch_add(bytes);
                                        decoded.push(std::move(f));
                                      });
  ASSERT_TRUE(node.wait_for_peers(1, 1, 10000));
  ASSERT_TRUE(depth.wait_for_readers(1, 10s));
  ASSERT_TRUE(range.wait_for_readers(1, 10s));
  ASSERT_TRUE(raw_reader.wait_for_writers(1, 10s));
  ASSERT_TRUE(remote.wait_for_publisher(10s));
  std::this_thread::sleep_for(300ms);  // the other side of each match

  const cv::Mat frame = pane_frame_mm();
  const uint64_t raw_frame_bytes = frame.total() * frame.elemSize();
  auto send = [&](uint64_t seq) {
    const int64_t stamp = static_cast<int64_t>(seq + 1) * kFramePeriodNs;
    ASSERT_TRUE(range.write(range_message(2.0f, stamp)));
    ASSERT_TRUE(depth.write(depth_message(frame, stamp, seq)));
    std::this_thread::sleep_for(100ms);  // 10 Hz
  };
  // Warm-up: the first write to each new reader is slow (docs/qos.md); not what is measured.
  constexpr uint64_t kWarmUp = 3, kFrames = 10;
  for (uint64_t seq = 0; seq < kWarmUp; ++seq) send(seq);
  ASSERT_EQ(raw.wait_for(kWarmUp, 3s), kWarmUp);
  ASSERT_EQ(decoded.wait_for(kWarmUp, 3s), kWarmUp);
  const uint64_t node_before = node_udp->bytes_received.load(), onboard_before = onboard_udp->bytes_received.load();
  const uint64_t ground_before = ground_udp->bytes_received.load(), compressed_before = compressed_bytes.load();
  for (uint64_t seq = kWarmUp; seq < kWarmUp + kFrames; ++seq) send(seq);
  EXPECT_EQ(raw.wait_for(kWarmUp + kFrames, 3s), kWarmUp + kFrames) << "the onboard raw subscriber";
  EXPECT_EQ(decoded.wait_for(kWarmUp + kFrames, 3s), kWarmUp + kFrames) << "the UDP-only ground station";
  const uint64_t node_in = node_udp->bytes_received.load() - node_before;
  const uint64_t onboard_in = onboard_udp->bytes_received.load() - onboard_before;
  const uint64_t ground_in = ground_udp->bytes_received.load() - ground_before;
  const uint64_t compressed = compressed_bytes.load() - compressed_before;
  std::printf("[node transports] %llu frames, bytes received by UDP: node %llu, onboard %llu, ground %llu "
              "(compressed payload %llu); one raw depth frame %llu\n",
              static_cast<unsigned long long>(kFrames), static_cast<unsigned long long>(node_in),
              static_cast<unsigned long long>(onboard_in), static_cast<unsigned long long>(ground_in),
              static_cast<unsigned long long>(compressed), static_cast<unsigned long long>(raw_frame_bytes));
  EXPECT_LT(node_in, raw_frame_bytes) << "depth frames reached the node over UDP";
  EXPECT_LT(onboard_in, raw_frame_bytes) << "raw fused frames reached the onboard subscriber over UDP";
  EXPECT_GE(ground_in, compressed) << "the compressed stream reached the ground station by UDP";
}

}  // namespace
}  // namespace glassfuse::test

int main(int argc, char** argv) { return glassfuse::test::run_all_tests_through_the_transports(argc, argv); }
