// Interop: a Cyclone DDS ground station (tools/cyclone-secure-check, Debian's libddsc and its
// DDS-Security plugins) with a `ground` enclave made by `glassfuse security` receives the compressed
// stream of a secured `glassfuse node`; without an enclave it receives nothing (docs/security.md).
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "component/component_fixture.hpp"
#include "glassfuse/security/keystore.hpp"
#include "support/child_process.hpp"
#include "support/test_keystore.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;

TEST(SecurityCyclone, GroundEnclaveOnCycloneReceivesTheCompressedStreamAndNoEnclaveNothing) {
  constexpr int kDomain = 219;
  const std::string keystore = make_test_keystore(::testing::TempDir(), "glassfuse_cyclone_keystore", node_sensors_ground());
  ChildProcess node({GLASSFUSE_CLI, "node", "--localhost", "--domain", std::to_string(kDomain), "--duration", "120",
                     "--quiet", "--keystore", keystore, "--enclave", "/onboard"},
                    ::testing::TempDir() + "glassfuse_cyclone_node.log");
  ASSERT_TRUE(node.started());
  dds::TransportOptions sensors_options = loopback_options(kDomain);
  sensors_options.security = security::enclave_files(keystore, "/sensors");
  dds::Participant sensors(sensors_options);
  const ComponentParameters topics;
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth(sensors, topics.depth_topic, "depth_writer");
  dds::Writer<msg::Range, msg::RangePubSubType> range(sensors, topics.range_topic, "range_writer");
  ASSERT_TRUE(depth.wait_for_readers(1, 20s)) << node.output();
  ASSERT_TRUE(range.wait_for_readers(1, 20s));
  // 10 Hz frames for as long as the checks run (the compressed stream flows only while subscribed).
  std::atomic<bool> stop{false};
  std::thread feeder([&] {
    const cv::Mat frame = pane_frame_mm();
    for (int i = 0; i < 600 && !stop.load(); ++i) {
      const int64_t stamp = (i + 1) * kFramePeriodNs;
      range.write(range_message(2.0f, stamp));
      depth.write(depth_message(frame, stamp, static_cast<uint64_t>(i)));
      std::this_thread::sleep_for(100ms);
    }
  });
  const std::string log = ::testing::TempDir() + "glassfuse_cyclone_check.log";
  int secured_exit = -1, clear_exit = -1;
  std::string secured_output, clear_output;
  {
    ChildProcess ground({CYCLONE_SECURE_CHECK, "--domain", std::to_string(kDomain), "--keystore", keystore, "--enclave",
                         "/ground", "--frames", "5", "--seconds", "25"},
                        log);
    secured_exit = ground.wait_exit(40s);
    secured_output = ground.output();
  }
  {
    ChildProcess outsider({CYCLONE_SECURE_CHECK, "--domain", std::to_string(kDomain), "--frames", "1", "--seconds", "8"},
                          log);
    clear_exit = outsider.wait_exit(20s);
    clear_output = outsider.output();
  }
  stop.store(true);
  feeder.join();
  EXPECT_EQ(secured_exit, 0) << secured_output << node.output();
  EXPECT_NE(secured_output.find("enclave /ground, matched 1 received 5"), std::string::npos) << secured_output;
  EXPECT_EQ(clear_exit, 1) << clear_output;
  EXPECT_NE(clear_output.find("unauthenticated, matched 0 received 0"), std::string::npos) << clear_output;
  EXPECT_EQ(node.stop(10s), 0) << node.output();
  fs::remove_all(keystore);
}

}  // namespace
}  // namespace glassfuse::test
