// The compressed radio-link stream of GlassFusionComponent: published only while subscribed,
// decoding to exactly the raw frame, decimated without gaps, its parameters checked; and the
// publisher thread: a subscriber that joins and leaves costs the others no frame.
#include "component_fixture.hpp"
#include "glassfuse/components/compressed_conversion.hpp"
#include "glassfuse/dds_tools/fused_subscription.hpp"

namespace glassfuse::test {
namespace {

class RemoteStreamTest : public ComponentTest {
 protected:
  void subscribe_compressed() {
    remote = std::make_unique<dds_tools::FusedSubscription>(
        *peer, dds_tools::FusedSubscriptionOptions{node->parameters().component.compressed_topic, true, true},
        [this](msg::FusedDepth&& f, size_t bytes, const std::string&) {
          wire_bytes.fetch_add(bytes);
          decoded.push(std::move(f));
        });
    ASSERT_TRUE(remote->wait_for_publisher(5s));
    std::this_thread::sleep_for(200ms);  // the writer's side of the match
  }
  void TearDown() override {
    remote.reset();
    ComponentTest::TearDown();
  }
  // At the camera's pace, so that newest-wins drops nothing (the tests count every frame).
  void send_paced(const cv::Mat& depth, int64_t stamp_ns, uint64_t seq) {
    send(depth, stamp_ns, seq);
    std::this_thread::sleep_for(60ms);
  }
  std::unique_ptr<dds_tools::FusedSubscription> remote;
  Inbox<msg::FusedDepth> decoded;
  std::atomic<size_t> wire_bytes{0};
};

TEST_F(RemoteStreamTest, PublishedOnlyWhileSubscribedAndDecodesToTheRawFrameExactly) {
  start(161);
  const cv::Mat depth = pane_frame_mm();
  for (int i = 0; i < 3; ++i) send_paced(depth, (i + 1) * kFramePeriodNs, i);
  ASSERT_EQ(fused.wait_for(3, 3s), 3u);
  EXPECT_EQ(node->diagnostics().remote_out, 0u) << "nobody listens: nothing compressed, nothing sent";

  subscribe_compressed();
  for (int i = 3; i < 8; ++i) send_paced(depth, (i + 1) * kFramePeriodNs, i);
  ASSERT_EQ(fused.wait_for(8, 3s), 8u);
  ASSERT_EQ(decoded.wait_for(5, 3s), 5u);
  const auto raw = fused.messages();
  const auto got = decoded.messages();
  for (size_t k = 0; k < got.size(); ++k) {
    const msg::FusedDepth& r = raw[3 + k];
    const msg::FusedDepth& c = got[k];
    EXPECT_EQ(c.header().seq(), r.header().seq());
    EXPECT_EQ(c.depth(), r.depth()) << "seq " << r.header().seq();
    EXPECT_EQ(c.glass_mask(), r.glass_mask());
    ASSERT_EQ(c.detections().size(), r.detections().size());
    if (!r.detections().empty()) {
      EXPECT_FLOAT_EQ(c.detections()[0].depth(), r.detections()[0].depth());
    }
  }
  ASSERT_FALSE(got.back().detections().empty()) << "the pane should be detected by then";
  // A pane frame is mostly one depth: it must shrink far below the raw 921,600 B.
  EXPECT_LT(wire_bytes.load() / got.size(), 100'000u);
  const auto d = wait_until_accounted(8, 2s);
  EXPECT_EQ(d.remote_out, 5u);
  EXPECT_EQ(d.remote_readers, 1);
  EXPECT_EQ(remote->loss().missing, 0u);
}

// For a subscriber that decodes on a thread of its own (the Foxglove bridge's worker): the message as
// it came, its loss still counted, no decoded frame from the listener, and the bytes decode to the raw frame.
TEST_F(RemoteStreamTest, TheUndecodedCallbackGetsTheCompressedMessageWithItsLossCounted) {
  start(165);
  std::atomic<int> decoded_on_listener{0};
  Inbox<msg::CompressedFusedDepth> packed;
  remote = std::make_unique<dds_tools::FusedSubscription>(
      *peer, dds_tools::FusedSubscriptionOptions{node->parameters().component.compressed_topic, true, true},
      [&](msg::FusedDepth&&, size_t, const std::string&) { decoded_on_listener.fetch_add(1); },
      [&](msg::CompressedFusedDepth&& c, const std::string&) { packed.push(std::move(c)); });
  ASSERT_TRUE(remote->wait_for_publisher(5s));
  std::this_thread::sleep_for(200ms);
  const cv::Mat depth = pane_frame_mm();
  for (int i = 0; i < 4; ++i) send_paced(depth, (i + 1) * kFramePeriodNs, i);
  ASSERT_EQ(fused.wait_for(4, 3s), 4u);
  ASSERT_EQ(packed.wait_for(4, 3s), 4u);
  const auto raw = fused.messages();
  const auto got = packed.messages();
  msg_conversion::FusedDecompressor decompressor;
  for (size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].publish_seq(), got[0].publish_seq() + k) << "the remote sequence has no gap";
    msg::FusedDepth out;
    std::string reason;
    ASSERT_TRUE(decompressor.decompress(got[k], out, reason)) << reason;
    EXPECT_EQ(out.header().seq(), raw[k].header().seq());
    EXPECT_EQ(out.depth(), raw[k].depth());
    EXPECT_EQ(out.glass_mask(), raw[k].glass_mask());
  }
  EXPECT_EQ(decoded_on_listener.load(), 0);
  EXPECT_EQ(remote->loss().received, 4u);
  EXPECT_EQ(remote->loss().missing, 0u);
  EXPECT_EQ(remote->undecodable(), 0u);
}

TEST_F(RemoteStreamTest, EveryNthDecimatesAndLeavesNoGapInTheRemoteSequence) {
  start(162, {{"remote.every_nth", int64_t{3}}});
  subscribe_compressed();
  const cv::Mat depth = pane_frame_mm();
  for (int i = 0; i < 9; ++i) send_paced(depth, (i + 1) * kFramePeriodNs, 10 + i);
  ASSERT_EQ(fused.wait_for(9, 3s), 9u);
  ASSERT_EQ(decoded.wait_for(3, 3s), 3u);
  EXPECT_EQ(decoded.wait_for(4, 300ms), 3u);
  const auto got = decoded.messages();
  EXPECT_EQ(got[0].header().seq(), 10u);
  EXPECT_EQ(got[1].header().seq(), 13u);
  EXPECT_EQ(got[2].header().seq(), 16u);
  EXPECT_EQ(remote->loss().received, 3u);
  EXPECT_EQ(remote->loss().missing, 0u) << "decimation is not loss";

  const auto reply = client->set({{"remote.every_nth", int64_t{1}}}, 3s);  // settable in flight
  ASSERT_TRUE(reply.successful()) << reply.reason();
  for (int i = 9; i < 12; ++i) send_paced(depth, (i + 1) * kFramePeriodNs, 10 + i);
  EXPECT_EQ(decoded.wait_for(6, 3s), 6u);
}

TEST_F(RemoteStreamTest, TheBandwidthCapIsFixedAtStartAndItsRangeIsChecked) {
  start(163, {{"remote.max_bytes_per_s", int64_t{4'000'000}}});
  EXPECT_EQ(node->parameters().component.remote_max_bytes_per_s, 4'000'000);
  auto reply = client->set({{"remote.max_bytes_per_s", int64_t{1000}}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_NE(reply.reason().find("read-only"), std::string::npos) << reply.reason();
  reply = client->set({{"remote.every_nth", int64_t{0}}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_NE(reply.reason().find("remote.every_nth"), std::string::npos) << reply.reason();
  // Capped (asynchronous, flow-controlled) publishing still delivers: every frame, one at a time
  // (back to back, newest-wins may rightly skip one on a loaded machine; seen in a run at load 5).
  subscribe_compressed();
  const cv::Mat depth = pane_frame_mm();
  for (int i = 0; i < 4; ++i) {
    send(depth, (i + 1) * kFramePeriodNs, i);
    ASSERT_EQ(decoded.wait_for(i + 1, 3s), static_cast<size_t>(i + 1)) << "frame " << i;
  }
}

// The measurement: the first write to a newly matched reader took ~320 ms on the
// worker. Now a viewer that comes and goes every few frames costs the recorder nothing.
TEST_F(RemoteStreamTest, ASubscriberJoiningAndLeavingCostsTheOthersNoFrame) {
  start(164);
  const cv::Mat depth = pane_frame_mm();
  constexpr int kFrames = 40;
  std::unique_ptr<dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>> viewer;
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < kFrames; ++i) {
    if (i % 5 == 0) {  // every half second: a viewer joins, or the one there leaves
      if (viewer) {
        viewer.reset();
      } else {
        viewer = std::make_unique<dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>>(
            *peer, node->parameters().component.fused_topic, "fused_reader", [](msg::FusedDepth&&) {});
      }
    }
    next += 100ms;
    std::this_thread::sleep_until(next);
    send(depth, (i + 1) * kFramePeriodNs, i);
  }
  viewer.reset();
  EXPECT_EQ(fused.wait_for(kFrames, 5s), static_cast<size_t>(kFrames));
  const auto d = wait_until_accounted(kFrames, 2s);
  EXPECT_EQ(count_of(d.dropped, "superseded"), 0u);
  EXPECT_EQ(count_of(d.dropped, "publish_superseded"), 0u);
  EXPECT_EQ(d.frames_out, static_cast<uint64_t>(kFrames));
}

}  // namespace
}  // namespace glassfuse::test
