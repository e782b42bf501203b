// The transports themselves, with intraprocess delivery switched off so that two participants in
// this process really go through shared memory or UDP on 127.0.0.1. 640x480 16UC1 at 10 Hz with
// the shipped depth QoS (best effort): no frame may be lost. Prints the measured latency.
#include <algorithm>
#include <cstdio>

#include "DepthFrame.h"
#include "DepthFramePubSubTypes.h"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "loopback.hpp"
#include "support/transports_test_main.hpp"

namespace glassfuse::test {
namespace {

using namespace std::chrono_literals;
namespace msg = glassfuse::msg;

struct StreamResult {
  size_t sent = 0;
  size_t received = 0;
  double median_ms = 0;
  double max_ms = 0;
};

msg::DepthFrame vga_depth_frame() {
  msg::DepthFrame frame;
  frame.width(640);
  frame.height(480);
  frame.encoding("16UC1");
  frame.step(1280);
  frame.data(std::vector<uint8_t>(614400, 0x33));
  return frame;
}

StreamResult stream_frames(dds::TransportMode mode, int domain, size_t count, std::chrono::milliseconds period) {
  dds::Participant sender(loopback_options(domain, mode));
  dds::Participant receiver(loopback_options(domain, mode));
  Inbox<msg::DepthFrame> inbox;
  std::vector<double> latency_ms;
  std::mutex latency_mutex;
  dds::Reader<msg::DepthFrame, msg::DepthFramePubSubType> reader(
      receiver, "depth", "depth_reader", [&](msg::DepthFrame&& frame) {
        const auto now = std::chrono::system_clock::now().time_since_epoch();
        const double sent_ns = frame.header().stamp().sec() * 1e9 + frame.header().stamp().nanosec();
        {
          std::lock_guard<std::mutex> lock(latency_mutex);
          latency_ms.push_back((std::chrono::duration<double, std::nano>(now).count() - sent_ns) / 1e6);
        }
        inbox.push(std::move(frame));
      });
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> writer(sender, "depth", "depth_writer");
  EXPECT_TRUE(writer.wait_for_readers(1, 10s));
  EXPECT_TRUE(reader.wait_for_writers(1, 10s));
  std::this_thread::sleep_for(200ms);  // let discovery settle both directions

  msg::DepthFrame frame = vga_depth_frame();
  StreamResult result;
  auto next = std::chrono::steady_clock::now();
  for (size_t seq = 0; seq < count; ++seq) {
    std::this_thread::sleep_until(next);
    next += period;
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count();
    frame.header().seq(seq);
    frame.header().stamp().sec(static_cast<int32_t>(ns / 1000000000));
    frame.header().stamp().nanosec(static_cast<uint32_t>(ns % 1000000000));
    if (writer.write(frame)) ++result.sent;
  }
  result.received = inbox.wait_for(count, 3s);
  std::lock_guard<std::mutex> lock(latency_mutex);
  if (!latency_ms.empty()) {
    std::sort(latency_ms.begin(), latency_ms.end());
    result.median_ms = latency_ms[latency_ms.size() / 2];
    result.max_ms = latency_ms.back();
  }
  return result;
}

void report(const char* name, const StreamResult& r) {
  std::printf("[transport] %-28s sent %zu received %zu lost %.1f %% median %.2f ms max %.2f ms\n", name, r.sent,
              r.received, r.sent ? 100.0 * static_cast<double>(r.sent - r.received) / static_cast<double>(r.sent) : 0.0,
              r.median_ms, r.max_ms);
}

TEST(DdsTransport, SharedMemoryCarries10HzVgaFramesWithoutLoss) {
  const auto result = stream_frames(dds::TransportMode::kShmOnly, 71, 50, 100ms);
  report("shm 10 Hz best effort", result);
  EXPECT_EQ(result.sent, 50u);
  EXPECT_EQ(result.received, 50u);
}

TEST(DdsTransport, LoopbackUdpCarries10HzVgaFramesWithoutLoss) {
  const auto result = stream_frames(dds::TransportMode::kUdpLoopbackOnly, 72, 50, 100ms);
  report("udp 127.0.0.1 10 Hz best effort", result);
  EXPECT_EQ(result.sent, 50u);
  EXPECT_EQ(result.received, 50u);
}

TEST(DdsTransport, LocalhostModeCarries10HzVgaFramesWithoutLoss) {
  const auto result = stream_frames(dds::TransportMode::kLocalhost, 73, 50, 100ms);
  report("localhost (shm+udp) 10 Hz", result);
  EXPECT_EQ(result.received, 50u);
}

// A stream of 10 VGA depth frames between two `--localhost` participants (shared memory + UDP on
// 127.0.0.1), each counting its UDP traffic: the UDP bytes the receiver got while streaming.
struct DepthTraffic {
  size_t received = 0;
  uint64_t udp_bytes_in = 0;
};

DepthTraffic depth_traffic(int domain, eprosima::fastdds::dds::ReliabilityQosPolicyKind writer_reliability) {
  auto options = loopback_options(domain);
  auto sender_udp = std::make_shared<dds::UdpTraffic>(), receiver_udp = std::make_shared<dds::UdpTraffic>();
  options.udp_traffic = sender_udp;
  dds::Participant sender(options);
  options.udp_traffic = receiver_udp;
  dds::Participant receiver(options);
  Inbox<msg::DepthFrame> inbox;
  dds::Reader<msg::DepthFrame, msg::DepthFramePubSubType> reader(receiver, "depth", "depth_reader",
                                                                 [&](msg::DepthFrame&& f) { inbox.push(std::move(f)); });
  auto qos = sender.writer_qos("depth_writer");
  qos.reliability().kind = writer_reliability;
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> writer(sender, "depth", qos, "depth_writer, adjusted");
  EXPECT_TRUE(writer.wait_for_readers(1, 10s));
  EXPECT_TRUE(reader.wait_for_writers(1, 10s));
  std::this_thread::sleep_for(200ms);
  msg::DepthFrame frame = vga_depth_frame();
  const uint64_t before = receiver_udp->bytes_received.load();
  constexpr size_t kFrames = 10;
  for (size_t seq = 0; seq < kFrames; ++seq) {
    frame.header().seq(seq);
    EXPECT_TRUE(writer.write(frame));
    std::this_thread::sleep_for(50ms);
  }
  DepthTraffic traffic;
  traffic.received = inbox.wait_for(kFrames, 3s);
  traffic.udp_bytes_in = receiver_udp->bytes_received.load() - before;
  return traffic;
}

// The camera's frames to the node on one host must take shared memory. Fast DDS 2.9 sends a
// BEST_EFFORT writer's samples over UDP even when both sides have shared memory (measured here as
// the control); a RELIABLE writer takes shared memory, and towards a BEST_EFFORT reader (the node's
// depth_reader) it repairs nothing, so the shipped depth_writer is RELIABLE (docs/qos.md).
TEST(DdsTransport, TheShippedDepthProfileCrossesOneHostThroughSharedMemory) {
  const auto shipped = depth_traffic(230, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
  const auto best_effort = depth_traffic(231, eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS);
  std::printf("[transport] 10 VGA depth frames over --localhost: RELIABLE writer %zu received, %llu B by UDP; "
              "BEST_EFFORT writer %zu received, %llu B by UDP\n",
              shipped.received, static_cast<unsigned long long>(shipped.udp_bytes_in), best_effort.received,
              static_cast<unsigned long long>(best_effort.udp_bytes_in));
  EXPECT_EQ(shipped.received, 10u);
  EXPECT_LT(shipped.udp_bytes_in, 614400u) << "depth frames went over UDP: discovery and heartbeats are far less";
  // The control: the counter sees a stream that does take UDP. If this fails with the frames
  // received, Fast DDS now sends best effort through shared memory and depth_writer may go back to it.
  EXPECT_GT(best_effort.udp_bytes_in, 5u * 614400u);
}

}  // namespace
}  // namespace glassfuse::test

int main(int argc, char** argv) { return glassfuse::test::run_all_tests_through_the_transports(argc, argv); }
