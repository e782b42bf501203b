// GlassFusionComponent over in-process loopback DDS (each test on a domain of its own).
#include <atomic>
#include <cmath>
#include <thread>

#include "component_fixture.hpp"
#include "glassfuse/parameter_table.hpp"
#include "glassfuse/pipeline.hpp"

namespace glassfuse::test {
namespace {

TEST_F(ComponentTest, PublishesOneFusedDepthPerFrameWithTheInputsStampAndSeq) {
  start(81);
  const cv::Mat depth = pane_frame_mm();
  for (int i = 0; i < 5; ++i) {
    send(depth, 1'000'000'000 + i * kFramePeriodNs, 100 + i);
    ASSERT_EQ(fused.wait_for(i + 1, 3s), static_cast<size_t>(i + 1)) << "frame " << i;
  }
  const auto out = fused.messages();
  ASSERT_EQ(out.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(out[i].header().seq(), 100u + i);
    EXPECT_EQ(msg_conversion::to_nanoseconds(out[i].header().stamp()), 1'000'000'000 + i * kFramePeriodNs);
    EXPECT_EQ(out[i].encoding(), "16UC1");
    EXPECT_EQ(out[i].depth().size(), 640u * 480u * 2u);
    EXPECT_EQ(out[i].glass_mask().size(), 640u * 480u);
    EXPECT_TRUE(out[i].sonar_used());
    EXPECT_FLOAT_EQ(out[i].sonar_range(), 2.0f);
  }
  // The sonar's 2 m agrees with the speckle's depth: confirmed on its first sighting
  // (tracker.sonar_agreement_m; without it the first frame would have no detection).
  ASSERT_EQ(out[0].detections().size(), 1u);
  EXPECT_EQ(out[0].detections()[0].hits(), 1u);
  ASSERT_EQ(out[4].detections().size(), 1u);
  const auto& d = out[4].detections()[0];
  EXPECT_NEAR(d.u(), 330.f, 1.f);
  EXPECT_NEAR(d.depth(), 2.0f, 0.005f);
  EXPECT_EQ(d.hits(), 5u);
  EXPECT_EQ(d.region().x_offset(), static_cast<uint32_t>(kTestPane.x));
  EXPECT_EQ(d.region().width(), static_cast<uint32_t>(kTestPane.width));
  const auto diag = wait_until_accounted(5, 2s);  // frames_out counts after the publisher's write returns
  EXPECT_EQ(diag.frames_in, 5u);
  EXPECT_EQ(diag.frames_out, 5u);
  EXPECT_EQ(count_of(diag.conditions, "sonar_used"), 5u);
  EXPECT_GT(diag.processing_p50_ms, 0.0);
}

TEST_F(ComponentTest, OnlineMaskAndDepthEqualTheLibraryRunOffline) {
  start(82);
  Pipeline offline;
  for (int i = 0; i < 4; ++i) {
    // The speckle drifts and the pane comes closer, so each frame differs.
    cv::Mat metres = framed_pane(kTestPane, 2.0f - 0.05f * i);
    draw_speckle(metres, {326.f + 3 * i, 232.f}, 16.f, 2.0f - 0.05f * i, 5.f);
    const cv::Mat depth = to_millimetres(metres);
    const int64_t stamp = i * kFramePeriodNs;
    send(depth, stamp, i, 2.0f - 0.05f * i);
    ASSERT_EQ(fused.wait_for(i + 1, 3s), static_cast<size_t>(i + 1));
    const auto& expected = offline.process(frame_of(depth, stamp), sonar_at(2.0 - 0.05 * i, stamp));
    const msg::FusedDepth online = fused.messages().back();
    EXPECT_EQ(cv::countNonZero(mask_of(online) != expected.mask), 0) << "frame " << i;
    const cv::Mat online_depth(480, 640, CV_16UC1, const_cast<uint8_t*>(online.depth().data()));
    EXPECT_EQ(cv::countNonZero(online_depth != expected.fused), 0) << "frame " << i;
    EXPECT_EQ(online.detections().size(), expected.detections.size());
  }
  EXPECT_GT(cv::countNonZero(mask_of(fused.messages().back())), 40000);
}

TEST_F(ComponentTest, RuntimeSetIsAppliedBetweenFramesAndAnnounced) {
  start(83);
  const cv::Mat depth = pane_frame_mm();
  // One frame at a time: back to back, the newest-wins worker may rightly skip the first.
  send(depth, 0, 0);
  ASSERT_EQ(fused.wait_for(1, 3s), 1u);
  send(depth, kFramePeriodNs, 1);  // wait: both frames out before the change
  ASSERT_EQ(fused.wait_for(2, 3s), 2u);
  ASSERT_EQ(fused.messages()[1].detections().size(), 1u);

  // No blob is a perfect circle: with threshold 1.0 nothing passes any more.
  const auto reply = client->set({{"circularity.threshold", 1.0}}, 3s);
  ASSERT_TRUE(reply.successful()) << reply.reason();
  ASSERT_EQ(events.wait_for(1, 3s), 1u);
  const auto event = events.messages()[0];
  EXPECT_EQ(event.node(), "/glassfuse");
  ASSERT_EQ(event.changed().size(), 1u);
  EXPECT_EQ(event.changed()[0].name(), "circularity.threshold");
  EXPECT_DOUBLE_EQ(event.changed()[0].value().double_value(), 1.0);

  const auto got = client->get({"circularity.threshold"}, 3s);
  ASSERT_EQ(got.parameters().size(), 1u);
  EXPECT_DOUBLE_EQ(got.parameters()[0].value().double_value(), 1.0);
  EXPECT_DOUBLE_EQ(node->parameters().pipeline.circularity.threshold, 1.0);

  send(depth, 2 * kFramePeriodNs, 2);
  ASSERT_EQ(fused.wait_for(3, 3s), 3u);
  send(depth, 3 * kFramePeriodNs, 3);
  ASSERT_EQ(fused.wait_for(4, 3s), 4u);
  EXPECT_TRUE(fused.messages()[3].detections().empty());
  EXPECT_EQ(cv::countNonZero(mask_of(fused.messages()[3])), 0);
}

TEST_F(ComponentTest, InvalidBatchIsRejectedWholeWithTheOffendingParameterNamed) {
  start(84);
  // The first value is fine; the second breaks r_in < r_out: nothing may change.
  auto reply = client->set({{"circularity.threshold", 0.7}, {"speckle.r_in", int64_t{30}}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_NE(reply.reason().find("speckle.r_in"), std::string::npos) << reply.reason();
  EXPECT_DOUBLE_EQ(node->parameters().pipeline.circularity.threshold, 0.5);
  EXPECT_EQ(node->parameters().pipeline.speckle.r_in, 11);

  reply = client->set({{"empty_space.threshold", 1.5}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_NE(reply.reason().find("outside [0, 1]"), std::string::npos) << reply.reason();

  reply = client->set({{"topics.depth", std::string("elsewhere")}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_NE(reply.reason().find("read-only"), std::string::npos) << reply.reason();
  EXPECT_EQ(node->parameters().component.depth_topic, "glassfuse/depth");

  reply = client->set({{"speckle.r_bright", std::string("big")}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_NE(reply.reason().find("speckle.r_bright"), std::string::npos);

  reply = client->set({{"no.such", 1.0}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_NE(reply.reason().find("no.such"), std::string::npos);

  EXPECT_EQ(events.wait_for(1, 300ms), 0u) << "a refused set announces nothing";
}

TEST_F(ComponentTest, AMistypedParameterNameGetsTheNearestOneInEveryOperation) {
  start(94);
  auto reply = client->set({{"speckle.r_inn", int64_t{12}}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_EQ(reply.reason(), "speckle.r_inn: no such parameter; did you mean 'speckle.r_in'?");
  EXPECT_EQ(node->parameters().pipeline.speckle.r_in, 11);
  reply = client->get({"speckle.r_inn"}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_EQ(reply.reason(), "speckle.r_inn: no such parameter; did you mean 'speckle.r_in'?");
  reply = client->describe({"topics.fussed"}, 3s);  // a node parameter, not a pipeline one
  EXPECT_FALSE(reply.successful());
  EXPECT_EQ(reply.reason(), "topics.fussed: no such parameter; did you mean 'topics.fused'?");
  reply = client->set({{"zzzz", 1.0}}, 3s);  // nothing near: no guess
  EXPECT_EQ(reply.reason(), "zzzz: no such parameter");
}

TEST_F(ComponentTest, PresetSwitchAtRuntimeChangesEveryValueOfThePreset) {
  start(85);
  const auto reply = client->set({{"preset", std::string("preset2")}}, 3s);
  ASSERT_TRUE(reply.successful()) << reply.reason();
  const auto p = node->parameters().pipeline;
  EXPECT_EQ(p.preset, "preset2");
  EXPECT_DOUBLE_EQ(p.circularity.threshold, 0.56);
  EXPECT_DOUBLE_EQ(p.empty_space.threshold, 0.07);
  ASSERT_EQ(events.wait_for(1, 3s), 1u);
  std::vector<std::string> names;
  const msg::ParameterEvent event = events.messages()[0];
  for (const auto& c : event.changed()) names.push_back(c.name());
  EXPECT_NE(std::find(names.begin(), names.end(), "circularity.threshold"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "empty_space.threshold"), names.end());

  const auto listed = client->list({"speckle"}, 3s);
  // Every speckle.* of the table: the paper's 7 and the 8 of the scale-aware stage.
  size_t speckle_parameters = 0;
  for (const auto& d : pipeline_parameter_descriptors()) speckle_parameters += d.name.rfind("speckle.", 0) == 0 ? 1 : 0;
  EXPECT_EQ(speckle_parameters, 15u);
  EXPECT_EQ(listed.names().size(), speckle_parameters);
  const auto described = client->describe({"topics.fused"}, 3s);
  ASSERT_EQ(described.descriptors().size(), 1u);
  EXPECT_TRUE(described.descriptors()[0].read_only());
}

TEST_F(ComponentTest, MissingOrStaleSonarRunsWithoutTheFilterAndSaysSo) {
  start(86);
  const cv::Mat depth = pane_frame_mm();
  send(depth, 5 * kFramePeriodNs, 0, 0.f);  // no sonar at all yet
  ASSERT_EQ(fused.wait_for(1, 3s), 1u);
  EXPECT_FALSE(fused.messages()[0].sonar_used());
  EXPECT_TRUE(std::isnan(fused.messages()[0].sonar_range()));

  ASSERT_TRUE(range_writer->write(range_message(2.0f, 0)));  // 0.5 s before the next frame: stale
  std::this_thread::sleep_for(20ms);
  send(depth, 5 * kFramePeriodNs + 1, 1, 0.f);
  ASSERT_EQ(fused.wait_for(2, 3s), 2u);
  EXPECT_FALSE(fused.messages()[1].sonar_used());

  ASSERT_TRUE(range_writer->write(range_message(6.45f, 6 * kFramePeriodNs)));  // the MB1020's "no echo"
  std::this_thread::sleep_for(20ms);
  send(depth, 6 * kFramePeriodNs, 2, 0.f);
  ASSERT_EQ(fused.wait_for(3, 3s), 3u);
  EXPECT_FALSE(fused.messages()[2].sonar_used());

  const auto d = node->diagnostics();
  EXPECT_EQ(count_of(d.conditions, "sonar_missing"), 1u);
  EXPECT_EQ(count_of(d.conditions, "sonar_stale"), 1u);
  EXPECT_EQ(count_of(d.conditions, "sonar_invalid"), 1u);
  EXPECT_NEAR(d.sonar_age_s, 0.0, 1e-9);
}

TEST_F(ComponentTest, MalformedMessagesAreRejectedAndCountedByReason) {
  start(87);
  const cv::Mat depth = pane_frame_mm();
  msg::DepthFrame short_data = depth_message(depth, 0, 0);
  short_data.data().resize(1000);
  msg::DepthFrame rgb = depth_message(depth, 0, 1);
  rgb.encoding("rgb8");
  msg::DepthFrame no_focal = depth_message(depth, 0, 2);
  no_focal.fx(0.f);
  msg::DepthFrame zero_size = depth_message(depth, 0, 3);
  zero_size.width(0);
  for (const auto* m : {&short_data, &rgb, &no_focal, &zero_size}) {
    ASSERT_TRUE(depth_writer->write(*m));
    std::this_thread::sleep_for(30ms);  // one at a time, so none is superseded
  }
  msg::Range nan_range = range_message(std::nanf(""), 0);
  ASSERT_TRUE(range_writer->write(nan_range));
  msg::Range bad_limits = range_message(1.0f, 0);
  bad_limits.max_range(0.1f);
  ASSERT_TRUE(range_writer->write(bad_limits));
  send(depth, kFramePeriodNs, 9);  // a good frame still goes through
  ASSERT_EQ(fused.wait_for(1, 3s), 1u);
  EXPECT_EQ(fused.wait_for(2, 200ms), 1u) << "nothing is published for a refused frame";
  EXPECT_EQ(fused.messages()[0].header().seq(), 9u);
  const auto d = node->diagnostics();
  EXPECT_EQ(d.frames_in, 5u);
  EXPECT_EQ(d.frames_out, 1u);
  EXPECT_EQ(count_of(d.rejected, "size_mismatch"), 2u);
  EXPECT_EQ(count_of(d.rejected, "unsupported_encoding"), 1u);
  EXPECT_EQ(count_of(d.rejected, "bad_intrinsics"), 1u);
  EXPECT_EQ(count_of(d.rejected, "range_not_finite"), 1u);
  EXPECT_EQ(count_of(d.rejected, "range_limits"), 1u);
}

TEST_F(ComponentTest, WhenBusyTheNewestFrameWinsAndEveryReplacedFrameIsCounted) {
  start(88);
  const cv::Mat depth = pane_frame_mm();
  constexpr int kBurst = 30;
  for (int i = 0; i < kBurst; ++i) ASSERT_TRUE(depth_writer->write(depth_message(depth, i * 1000, i)));
  const DiagnosticsSnapshot d = wait_until_accounted(kBurst, 5s);
  EXPECT_EQ(d.frames_in, static_cast<uint64_t>(kBurst));
  // Each frame is published or replaced: by a newer one before the pipeline (superseded) or, on a
  // slow machine (the sanitizer build), before the publisher (publish_superseded).
  EXPECT_EQ(d.frames_out + count_of(d.dropped, "superseded") + count_of(d.dropped, "publish_superseded"),
            static_cast<uint64_t>(kBurst));
  EXPECT_GT(count_of(d.dropped, "superseded"), 0u) << "a 30-frame burst outruns a ~5 ms pipeline";
  ASSERT_EQ(fused.wait_for(d.frames_out, 3s), d.frames_out);
  EXPECT_EQ(fused.messages().back().header().seq(), static_cast<uint64_t>(kBurst - 1)) << "the last frame always wins";
}

// A stall while the camera is there counts; the idle time after it left (a replay that ended)
// does not: Fast DDS fires the 150 ms deadline on (a clean 60-frame run showed 207 misses).
TEST_F(ComponentTest, DeadlineMissesAreNotCountedAfterTheCameraLeft) {
  start(93);
  const cv::Mat depth = pane_frame_mm();
  for (int i = 0; i < 3; ++i) {
    send(depth, i * kFramePeriodNs, i);
    ASSERT_EQ(fused.wait_for(i + 1, 3s), static_cast<size_t>(i + 1));
  }
  std::this_thread::sleep_for(700ms);  // the camera stalls: ~4 deadlines of 150 ms
  const uint64_t stalled = node->diagnostics().deadline_misses;
  EXPECT_GE(stalled, 2u) << "a stall with the camera matched is a miss";
  depth_writer.reset();  // the camera leaves
  std::this_thread::sleep_for(300ms);
  const uint64_t left = node->diagnostics().deadline_misses;
  std::this_thread::sleep_for(1500ms);  // 10 deadline periods without a camera
  EXPECT_EQ(node->diagnostics().deadline_misses, left) << "idle time without a camera is no stall";
}

TEST_F(ComponentTest, PublishesDiagnosticsAtTheConfiguredPeriod) {
  start(89, {{"diagnostics.period_s", 0.2}});
  send(pane_frame_mm(), 0, 0);
  ASSERT_EQ(fused.wait_for(1, 3s), 1u);
  ASSERT_GE(diagnostics.wait_for(3, 3s), 3u);
  const auto last = diagnostics.messages().back();
  EXPECT_EQ(last.node(), "/glassfuse");
  EXPECT_EQ(last.frames_in(), 1u);
  EXPECT_EQ(last.frames_out(), 1u);
  EXPECT_GT(last.processing_p50_ms(), 0.f);
  const auto arrivals = diagnostics.arrivals();
  const double gap = std::chrono::duration<double>(arrivals[2] - arrivals[1]).count();
  EXPECT_NEAR(gap, 0.2, 0.1);
}

TEST_F(ComponentTest, LateJoiningGroundStationGetsOnlyFramesAfterItJoined) {
  start(90);
  const cv::Mat depth = pane_frame_mm();
  for (int i = 0; i < 3; ++i) {
    send(depth, i * kFramePeriodNs, i);
    ASSERT_EQ(fused.wait_for(i + 1, 3s), static_cast<size_t>(i + 1));
  }
  Inbox<msg::FusedDepth> late;
  dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType> late_reader(
      *peer, node->parameters().component.fused_topic, "fused_reader",
      [&](msg::FusedDepth&& m) { late.push(std::move(m)); });
  ASSERT_TRUE(late_reader.wait_for_writers(1, 5s));
  std::this_thread::sleep_for(200ms);  // the writer's side of the match, too
  EXPECT_EQ(late.wait_for(1, 200ms), 0u) << "VOLATILE: no history for late joiners";
  for (int i = 3; i < 6; ++i) {
    send(depth, i * kFramePeriodNs, i);
    ASSERT_EQ(fused.wait_for(i + 1, 3s), static_cast<size_t>(i + 1));
  }
  ASSERT_EQ(late.wait_for(3, 3s), 3u);
  EXPECT_EQ(late.messages()[0].header().seq(), 3u);
}

TEST_F(ComponentTest, SetsWhileFramesStreamNeverTearAFrame) {
  start(92);
  const cv::Mat depth = pane_frame_mm();
  std::atomic<bool> streaming{true};
  int sets = 0, refused = 0;
  // A client flips the circularity threshold (detections on / off) as fast as the node answers.
  std::thread flipper([&] {
    while (streaming.load()) {
      const double threshold = sets % 2 == 0 ? 1.0 : 0.5;
      const auto reply = client->set({{"circularity.threshold", threshold}}, 3s);
      refused += reply.successful() ? 0 : 1;
      ++sets;
    }
  });
  constexpr int kFrames = 60;
  for (int i = 0; i < kFrames; ++i) {
    send(depth, i * kFramePeriodNs, i);
    std::this_thread::sleep_for(8ms);
  }
  streaming.store(false);
  flipper.join();
  const DiagnosticsSnapshot d = wait_until_accounted(kFrames, 5s);
  EXPECT_EQ(d.frames_out + count_of(d.dropped, "superseded") + count_of(d.dropped, "publish_superseded"),
            static_cast<uint64_t>(kFrames));
  EXPECT_GT(sets, 5);
  EXPECT_EQ(refused, 0);
  ASSERT_EQ(fused.wait_for(d.frames_out, 3s), d.frames_out);
  // Each message is one frame under one parameter set: its mask and its detections agree.
  int with_glass = 0, without = 0;
  for (const auto& f : fused.messages()) {
    uint64_t filled = 0;
    for (const auto& det : f.detections()) filled += det.filled_pixels();
    EXPECT_EQ(static_cast<uint64_t>(cv::countNonZero(mask_of(f))), filled) << "seq " << f.header().seq();
    (f.detections().empty() ? without : with_glass) += 1;
  }
  EXPECT_GT(with_glass + without, 0);
}

}  // namespace
}  // namespace glassfuse::test
