// The node's pane map over loopback DDS: poses in, GlassMap out (transient-local, so a late
// subscriber gets it), map-filled detections in FusedDepth, map.enabled and map.reset at runtime.
#include "GlassMapPubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "component_fixture.hpp"
#include "glassfuse/components/map_messages.hpp"

namespace glassfuse::test {
namespace {

constexpr int kMapDomain = 121, kNoPoseDomain = 122;  // of these tests only

class ComponentMapTest : public ComponentTest {
 protected:
  void start_with_poses(int domain) {
    start(domain);
    pose_writer = std::make_unique<dds::Writer<msg::PoseStamped, msg::PoseStampedPubSubType>>(
        *peer, node->parameters().component.pose_topic, "pose_writer");
    ASSERT_TRUE(pose_writer->wait_for_readers(1, 5s));
  }

  // The camera at the origin, looking along +z (the world is the camera's first frame).
  void send_pose(int64_t stamp_ns) {
    CameraPose pose;
    pose.stamp_ns = stamp_ns;
    msg::PoseStamped m;
    map_messages::fill_pose(pose, "world", 0, m);
    ASSERT_TRUE(pose_writer->write(m));
  }

  // A ground station that subscribes only now.
  std::unique_ptr<dds::Reader<msg::GlassMap, msg::GlassMapPubSubType>> late_map_reader(Inbox<msg::GlassMap>& inbox) {
    station = std::make_unique<dds::Participant>(options_);
    return std::make_unique<dds::Reader<msg::GlassMap, msg::GlassMapPubSubType>>(
        *station, node->parameters().component.map_topic, "map_reader",
        [&inbox](msg::GlassMap&& m) { inbox.push(std::move(m)); });
  }

  void TearDown() override {
    pose_writer.reset();
    station.reset();
    ComponentTest::TearDown();
  }

  std::unique_ptr<dds::Writer<msg::PoseStamped, msg::PoseStampedPubSubType>> pose_writer;
  std::unique_ptr<dds::Participant> station;
};

size_t confirmed(const msg::GlassMap& m) {
  size_t n = 0;
  for (const auto& p : m.panes()) n += p.confirmed() ? 1 : 0;
  return n;
}

TEST_F(ComponentMapTest, PaneFromSpecklesIsFilledWithoutThemAndALateSubscriberGetsTheMap) {
  start_with_poses(kMapDomain);
  const cv::Mat with_speckle = pane_frame_mm();
  const cv::Mat without_speckle = to_millimetres(framed_pane(kTestPane, 2.0f));
  int64_t stamp = 1'000'000'000;
  uint64_t seq = 0;
  // Frame 1 confirms the track; frames 1-3 are the map's 3 observations.
  for (int i = 0; i < 5; ++i, stamp += kFramePeriodNs) {
    send_pose(stamp);
    send(with_speckle, stamp, seq++);
    ASSERT_EQ(fused.wait_for(seq, 3s), seq);
  }
  // No speckle now: the map fills the pane.
  send_pose(stamp);
  send(without_speckle, stamp, seq++);
  ASSERT_EQ(fused.wait_for(seq, 3s), seq);
  const msg::FusedDepth last = fused.messages().back();
  ASSERT_EQ(last.detections().size(), 1u);
  EXPECT_EQ(last.detections()[0].source(), 1) << "the fill should come from the map";
  EXPECT_GE(last.detections()[0].filled_pixels(), static_cast<uint32_t>(kTestPane.area() * 9 / 10));
  const auto diag = node->diagnostics();
  EXPECT_EQ(count_of(diag.conditions, "map_used"), 6u);
  EXPECT_EQ(count_of(diag.conditions, "map_filled"), 1u);

  // A ground station joining now, with no frame after it: transient-local hands it the map.
  Inbox<msg::GlassMap> maps;
  auto reader = late_map_reader(maps);
  ASSERT_GE(maps.wait_for(1, 5s), 1u) << "the late subscriber got no map";
  const msg::GlassMap first = maps.messages().front();
  ASSERT_EQ(confirmed(first), 1u);
  const auto& pane = first.panes()[0];
  EXPECT_NEAR(std::abs(pane.normal()[2]), 1.0, 0.01);  // facing the camera along z
  EXPECT_NEAR(std::abs(pane.offset()), 2.0, 0.02);
  EXPECT_GE(pane.observations(), 3u);
  EXPECT_GE(pane.polygon().size(), 4u);

  // map.enabled false: the same speckle-free frame shows nothing.
  ASSERT_TRUE(client->set({{"map.enabled", false}}, 3s).successful());
  send_pose(stamp += kFramePeriodNs);
  send(without_speckle, stamp, seq++);
  ASSERT_EQ(fused.wait_for(seq, 3s), seq);
  EXPECT_TRUE(fused.messages().back().detections().empty());
  // Back on, then map.reset: the map is cleared, published as such, and fills nothing any more.
  ASSERT_TRUE(client->set({{"map.enabled", true}}, 3s).successful());
  ASSERT_TRUE(client->set({{"map.reset", true}}, 3s).successful());
  send_pose(stamp += kFramePeriodNs);
  send(without_speckle, stamp, seq++);
  ASSERT_EQ(fused.wait_for(seq, 3s), seq);
  EXPECT_TRUE(fused.messages().back().detections().empty());
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < until && !maps.messages().back().panes().empty()) std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(maps.messages().back().panes().empty());
  EXPECT_GT(maps.messages().back().revision(), first.revision());
  EXPECT_EQ(std::get<bool>(get_node_parameter(node->parameters(), "map.reset")), false);
}

TEST_F(ComponentMapTest, WithoutPosesTheNodeRunsAsBeforeAndSaysSo) {
  start(kNoPoseDomain);
  const cv::Mat with_speckle = pane_frame_mm();
  const cv::Mat without_speckle = to_millimetres(framed_pane(kTestPane, 2.0f));
  int64_t stamp = 1'000'000'000;
  for (uint64_t seq = 0; seq < 6; ++seq, stamp += kFramePeriodNs) {
    send(seq < 5 ? with_speckle : without_speckle, stamp, seq);
    ASSERT_EQ(fused.wait_for(seq + 1, 3s), seq + 1);
  }
  EXPECT_TRUE(fused.messages().back().detections().empty());
  for (const auto& f : fused.messages()) {
    for (const auto& d : f.detections()) EXPECT_EQ(d.source(), 0);
  }
  EXPECT_EQ(count_of(node->diagnostics().conditions, "map_no_pose"), 6u);
}

}  // namespace
}  // namespace glassfuse::test
