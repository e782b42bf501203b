// The node's pane map over loopback DDS: poses in, GlassMap out (transient-local, so a late
// subscriber gets it), map-filled detections in FusedDepth, map.enabled and map.reset at runtime.
#include "GlassMapPubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "component_fixture.hpp"
#include "glassfuse/components/map_messages.hpp"
#include "glassfuse/io/map_file.hpp"

namespace glassfuse::test {
namespace {

constexpr int kMapDomain = 121, kNoPoseDomain = 122, kPriorDomain = 186;  // of these tests only

class ComponentMapTest : public ComponentTest {
 protected:
  void start_with_poses(int domain, std::vector<ParameterAssignment> overrides = {}) {
    start(domain, std::move(overrides));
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

// An earlier flight's map: the test pane (5 px inside its frame) at 2 m, in the world frame of a
// camera at the origin looking along +z, as pane 7 with 12 observations.
std::string write_prior(const std::string& name, const std::string& frame_id = "world") {
  const CameraIntrinsics k = vga_intrinsics();
  io::MapFile map;
  map.frame_id = frame_id;
  io::MapFilePane pane;
  pane.id = 7;
  pane.confirmed = true;
  pane.observations = 12;
  pane.normal = Eigen::Vector3d::UnitZ();
  pane.offset = 2.0;
  const cv::Rect inner(kTestPane.x + 5, kTestPane.y + 5, kTestPane.width - 10, kTestPane.height - 10);
  for (const cv::Point& p : {inner.tl(), cv::Point(inner.br().x, inner.y), inner.br(), cv::Point(inner.x, inner.br().y)}) {
    pane.polygon.emplace_back(2.0 * (p.x - k.cx) / k.fx, 2.0 * (p.y - k.cy) / k.fy, 2.0);
  }
  map.panes.push_back(pane);
  const std::string path = ::testing::TempDir() + "/glassfuse_node_prior_" + name + ".yaml";
  io::write_map_file(path, map);
  return path;
}

TEST_F(ComponentMapTest, StartsFromAPriorMapAndRefusesABadOne) {
  // A bad prior refuses the start, with the file and the reason, before any DDS entity exists.
  const std::string other_frame = write_prior("odom", "odom");
  GlassFusionOptions refused;
  refused.transport = loopback_options(kPriorDomain);
  refused.overrides = {{"map.prior_file", other_frame}};
  try {
    GlassFusionComponent node_with_bad_prior(refused);
    ADD_FAILURE() << "a node started with a prior map in another frame";
  } catch (const io::DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find(other_frame), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("frame_id 'odom'"), std::string::npos) << e.what();
  }

  const std::string prior = write_prior("good");
  start_with_poses(kPriorDomain, {{"map.prior_file", prior}});
  EXPECT_EQ(std::get<std::string>(get_node_parameter(node->parameters(), "map.prior_file")), prior);
  // The very first frame, with no speckle ever seen: the prior pane is filled.
  const cv::Mat without_speckle = to_millimetres(framed_pane(kTestPane, 2.0f));
  int64_t stamp = 1'000'000'000;
  uint64_t seq = 0;
  send_pose(stamp);
  send(without_speckle, stamp, seq++);
  ASSERT_EQ(fused.wait_for(seq, 3s), seq);
  ASSERT_EQ(fused.messages().back().detections().size(), 1u);
  const msg::GlassDetection fill = fused.messages().back().detections()[0];  // messages() is a copy
  EXPECT_EQ(fill.source(), 1) << "the fill should come from the map";
  EXPECT_EQ(fill.track_id(), 7u);
  EXPECT_GE(fill.filled_pixels(), static_cast<uint32_t>((kTestPane.width - 10) * (kTestPane.height - 10) * 9 / 10));
  Inbox<msg::GlassMap> maps;
  auto reader = late_map_reader(maps);
  ASSERT_GE(maps.wait_for(1, 5s), 1u);
  ASSERT_EQ(confirmed(maps.messages().back()), 1u);
  EXPECT_EQ(maps.messages().back().panes()[0].id(), 7u);
  // The 12 saved, and the first frame's: the frame encloses the pane's opening (docs/map.md).
  EXPECT_EQ(maps.messages().back().panes()[0].observations(), 13u);

  // At runtime the prior is read-only (a start-up option, test_parameter_disclosure.cpp): refused
  // unread, and the map is kept.
  const std::string missing = ::testing::TempDir() + "/glassfuse_node_prior_missing.yaml";
  for (const std::string& bad : {other_frame, missing}) {
    const auto reply = client->set({{"map.prior_file", bad}}, 3s);
    EXPECT_FALSE(reply.successful());
    EXPECT_NE(reply.reason().find("read-only"), std::string::npos) << reply.reason();
  }
  EXPECT_EQ(std::get<std::string>(get_node_parameter(node->parameters(), "map.prior_file")), prior);
  send_pose(stamp += kFramePeriodNs);
  send(without_speckle, stamp, seq++);
  ASSERT_EQ(fused.wait_for(seq, 3s), seq);
  EXPECT_EQ(fused.messages().back().detections().size(), 1u) << "a refused prior must leave the map as it was";
  // map.reset clears the prior panes too.
  ASSERT_TRUE(client->set({{"map.reset", true}}, 3s).successful());
  send_pose(stamp += kFramePeriodNs);
  send(without_speckle, stamp, seq++);
  ASSERT_EQ(fused.wait_for(seq, 3s), seq);
  EXPECT_TRUE(fused.messages().back().detections().empty());
}

}  // namespace
}  // namespace glassfuse::test
