// The node as its own process (`glassfuse node`), driven from this one over loopback DDS: the
// shape of the onboard deployment, where the ToF driver and the fusion node are separate processes.
#include <thread>

#include "component_fixture.hpp"
#include "support/child_process.hpp"

namespace glassfuse::test {
namespace {

TEST(TwoProcesses, NodeProcessFusesFramesAndServesParametersAcrossProcesses) {
  constexpr int kDomain = 91;
  ChildProcess node({GLASSFUSE_CLI, "node", "--localhost", "--domain", std::to_string(kDomain), "--duration", "60", "--quiet"},
                    ::testing::TempDir() + "glassfuse_node_91.log");
  ASSERT_TRUE(node.started());
  dds::Participant peer(loopback_options(kDomain));
  const ComponentParameters topics;
  Inbox<msg::FusedDepth> fused;
  dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType> reader(
      peer, topics.fused_topic, "fused_reader_reliable", [&](msg::FusedDepth&& m) { fused.push(std::move(m)); });
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth(peer, topics.depth_topic, "depth_writer");
  dds::Writer<msg::Range, msg::RangePubSubType> range(peer, topics.range_topic, "range_writer");
  ParameterClient client(peer, "/glassfuse");
  ASSERT_TRUE(depth.wait_for_readers(1, 10s)) << node.output();
  ASSERT_TRUE(range.wait_for_readers(1, 10s));
  ASSERT_TRUE(reader.wait_for_writers(1, 10s));
  ASSERT_TRUE(client.wait_for_service(10s));
  std::this_thread::sleep_for(200ms);  // both sides of each match

  const cv::Mat frame = pane_frame_mm();
  for (int i = 0; i < 10; ++i) {
    const int64_t stamp = i * kFramePeriodNs;
    ASSERT_TRUE(range.write(range_message(2.0f, stamp)));
    ASSERT_TRUE(depth.write(depth_message(frame, stamp, i)));
    std::this_thread::sleep_for(100ms);  // 10 Hz
  }
  ASSERT_EQ(fused.wait_for(10, 5s), 10u) << node.output();
  const auto out = fused.messages();
  for (int i = 0; i < 10; ++i) EXPECT_EQ(out[i].header().seq(), static_cast<uint64_t>(i));
  EXPECT_TRUE(out[9].sonar_used());
  ASSERT_EQ(out[9].detections().size(), 1u);
  EXPECT_NEAR(out[9].detections()[0].depth(), 2.0f, 0.005f);

  const auto refused = client.set({{"speckle.r_out", int64_t{5}}}, 3s);  // below r_in = 11
  EXPECT_FALSE(refused.successful());
  EXPECT_NE(refused.reason().find("speckle.r"), std::string::npos) << refused.reason();
  const auto accepted = client.set({{"preset", std::string("preset2")}}, 3s);
  EXPECT_TRUE(accepted.successful()) << accepted.reason();
  const auto got = client.get({"circularity.threshold"}, 3s);
  ASSERT_EQ(got.parameters().size(), 1u);
  EXPECT_DOUBLE_EQ(got.parameters()[0].value().double_value(), 0.56);

  EXPECT_EQ(node.stop(5s), 0) << node.output();
  EXPECT_NE(node.output().find("stopped: in 10 out 10"), std::string::npos) << node.output();
}

}  // namespace
}  // namespace glassfuse::test
