// The node's resident memory after an oversized frame, measured on a real `glassfuse node` process
// over each transport (UDP on 127.0.0.1, and shared memory + UDP): one 8192x8192 32FC1 DepthFrame
// (256 MiB) between VGA frames. Issue 27 measured the node at 335 MB after it (73 MB idle), never
// returning. The node must count the frame (refused as too_large when it arrives whole, or lost in
// transport when Fast DDS drops a fragment of it) and its RSS return to within 20 MB of steady:
// the depth reader's payloads are allocated per sample (config/qos.xml, historyMemoryPolicy).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "DepthFramePubSubTypes.h"
#include "dds/loopback.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/dds/writer.hpp"
#include "support/spawn.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

double rss_mb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return -1;
}

msg::DepthFrame frame(int width, int height, int type, uint64_t seq) {
  msg::DepthFrame m;
  const cv::Mat depth(height, width, type, type == CV_32FC1 ? cv::Scalar(1.5) : cv::Scalar(1500));
  msg_conversion::fill_depth_frame(depth, {500, 500, width / 2.0, height / 2.0}, static_cast<int64_t>(seq + 1) * 100000000, seq,
                                   "tof", m);
  return m;
}

struct Measured {
  double steady = 0, peak = 0, after = 0;
  std::string summary;
};

Measured measure(int domain, bool no_shm) {
  const std::string log = (fs::path(::testing::TempDir()) / ("glassfuse_node_memory_" + std::to_string(domain) + ".log")).string();
  std::vector<std::string> args{GLASSFUSE_CLI, "node", "--localhost", "--domain", std::to_string(domain), "--quiet"};
  if (no_shm) args.emplace_back("--no-shm");
  const pid_t node = spawn_process(args, log);
  Measured m;
  {
    dds::Participant peer(loopback_options(domain, no_shm ? dds::TransportMode::kUdpLoopbackOnly : dds::TransportMode::kLocalhost));
    dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> writer(peer, "glassfuse/depth", "depth_writer");
    EXPECT_TRUE(writer.wait_for_readers(1, 20s));
    uint64_t seq = 0;
    const auto send_vga = [&] {  // ten VGA frames at 10 Hz: the node's steady state
      msg::DepthFrame f = frame(640, 480, CV_16UC1, 0);
      for (int i = 0; i < 10; ++i, ++seq) {
        f.header().seq(seq);
        writer.write(f);
        std::this_thread::sleep_for(100ms);
      }
    };
    send_vga();
    std::this_thread::sleep_for(1s);
    m.steady = rss_mb(node);
    {
      const msg::DepthFrame huge = frame(8192, 8192, CV_32FC1, seq++);
      writer.write(huge);
      for (int i = 0; i < 30; ++i) {
        std::this_thread::sleep_for(100ms);
        m.peak = std::max(m.peak, rss_mb(node));
      }
    }
    send_vga();
    std::this_thread::sleep_for(2s);
    m.after = rss_mb(node);
  }
  ::kill(node, SIGINT);
  int status = 0;
  wait_or_stop(node, 10s, status);
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  m.summary = s.str();
  return m;
}

// The node's summary counts the big frame: refused (too_large) or lost in transport.
bool counted(const std::string& summary) {
  return summary.find("too_large=1") != std::string::npos || summary.find("lost_in_transport=") != std::string::npos;
}

TEST(NodeMemory, AnOversizedFrameIsCountedAndItsMemoryReturnsOverUdp) {
  const Measured m = measure(211, /*no_shm=*/true);
  std::printf("UDP: steady %.1f MB, peak %.1f MB, after %.1f MB\n%s\n", m.steady, m.peak, m.after, m.summary.c_str());
  EXPECT_TRUE(counted(m.summary)) << m.summary;
  EXPECT_LT(m.after - m.steady, 20.0);
}

TEST(NodeMemory, AnOversizedFrameIsCountedAndItsMemoryReturnsOverSharedMemory) {
  const Measured m = measure(212, /*no_shm=*/false);
  std::printf("SHM: steady %.1f MB, peak %.1f MB, after %.1f MB\n%s\n", m.steady, m.peak, m.after, m.summary.c_str());
  EXPECT_TRUE(counted(m.summary)) << m.summary;
  EXPECT_LT(m.after - m.steady, 20.0);
}

}  // namespace
}  // namespace glassfuse::test
