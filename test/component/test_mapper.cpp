// MapperComponent on loopback DDS: FusedDepth + pose in, OctomapBinary out. Domains 178, 179, 181,
// 182 (171-173 are test_lossy_link's: under ctest -j2 the two could share a domain at once);
// its ROS 2 wire (--ros2: geometry_msgs/PoseStamped in, octomap_msgs/Octomap out) 176-177.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>
#include <unistd.h>

#include "FusedDepthPubSubTypes.h"
#include "OctomapBinaryPubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "core/synthetic.hpp"
#include "geometry_msgs_PoseStampedPubSubTypes.h"
#include "glassfuse/ros/glassfuse_messages.hpp"
#include "glassfuse/ros/ros2_topics.hpp"
#include "octomap_msgs_OctomapPubSubTypes.h"
#include "dds/loopback.hpp"
#include "glassfuse/components/map_messages.hpp"
#include "glassfuse/components/mapper_component.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/parameter_client.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/errors.hpp"

namespace glassfuse::test {
namespace {

using namespace std::chrono_literals;
using OctomapReader = dds::Reader<msg::OctomapBinary, msg::OctomapBinaryPubSubType>;
constexpr int64_t kSecond = 1'000'000'000;

// A wall 2 m ahead of the camera (16UC1 mm), the right third marked as glass.
msg::FusedDepth wall_frame(int64_t stamp_ns, uint64_t seq) {
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(2000));
  cv::Mat mask(480, 640, CV_8UC1, cv::Scalar(0));
  mask.colRange(427, 640).setTo(255);
  msg::FusedDepth m;
  m.header().stamp(msg_conversion::to_time(stamp_ns));
  m.header().seq(seq);
  m.width(640);
  m.height(480);
  m.encoding("16UC1");
  m.step(640 * 2);
  m.depth().assign(depth.data, depth.data + depth.total() * depth.elemSize());
  m.glass_mask().assign(mask.data, mask.data + mask.total());
  return m;
}

msg::PoseStamped pose_at(int64_t stamp_ns, double x) {
  CameraPose pose;
  pose.stamp_ns = stamp_ns;
  pose.position = {x, 0, 0};
  msg::PoseStamped m;
  map_messages::fill_pose(pose, "world", 1, m);
  return m;
}

// Finest occupied cells of a tree as integer keys, a pruned leaf expanded.
std::set<std::tuple<int, int, int>> occupied_keys(const octomap::OcTree& tree) {
  std::set<std::tuple<int, int, int>> keys;
  const unsigned depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const int n = 1 << (depth - it.getDepth());
    const auto k = it.getKey();
    const int base = n / 2;  // the key of a coarse leaf is its centre
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l) keys.emplace(k[0] - base + i, k[1] - base + j, k[2] - base + l);
  }
  return keys;
}

std::set<std::tuple<int, int, int>> keys_of(const std::vector<occupancy::OccupiedCell>& cells, const octomap::OcTree& tree) {
  std::set<std::tuple<int, int, int>> keys;
  for (const auto& c : cells) {
    const auto k = tree.coordToKey(c.x, c.y, c.z);
    keys.emplace(k[0], k[1], k[2]);
  }
  return keys;
}

std::unique_ptr<octomap::OcTree> read_tree(const msg::OctomapBinary& m) {
  auto tree = std::make_unique<octomap::OcTree>(m.resolution());
  std::istringstream in(std::string(m.data().begin(), m.data().end()));
  if (!tree->readBinaryData(in)) return nullptr;
  return tree;
}

class MapperTest : public ::testing::Test {
 protected:
  void start(int domain, std::vector<ParameterAssignment> overrides = {},
             std::optional<MapperRos2Topics> ros2 = std::nullopt) {
    options_ = loopback_options(domain);
    MapperOptions mapper_options;
    mapper_options.transport = options_;
    mapper_options.transport.name = "mapper_under_test";
    mapper_options.overrides = std::move(overrides);
    mapper_options.ros2 = ros2;
    mapper = std::make_unique<MapperComponent>(mapper_options);
    peer = std::make_unique<dds::Participant>(options_);
    const MapperParameters p = mapper->parameters();
    fused_writer = std::make_unique<dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType>>(*peer, p.fused_topic, "fused_writer");
    pose_writer = std::make_unique<dds::Writer<msg::PoseStamped, msg::PoseStampedPubSubType>>(*peer, p.pose_topic, "pose_writer");
    client = std::make_unique<ParameterClient>(*peer, mapper->fully_qualified_name());
    ASSERT_TRUE(mapper->wait_for_peers(1, 0, 5000));
    // With the ROS 2 wire nothing reads glassfuse's pose topic.
    if (!mapper_options.ros2) {
      ASSERT_TRUE(pose_writer->wait_for_readers(1, 5s));
    }
    ASSERT_TRUE(client->wait_for_service(5s));
  }

  // A pose at the frame's stamp unless `with_pose` is false, then the frame.
  void send(int64_t stamp_ns, uint64_t seq, bool with_pose = true) {
    if (with_pose) {
      ASSERT_TRUE(pose_writer->write(pose_at(stamp_ns, 0.0)));
      std::this_thread::sleep_for(5ms);  // odometry before the fused frame, as on the drone
    }
    ASSERT_TRUE(fused_writer->write(wall_frame(stamp_ns, seq)));
  }

  // Diagnostics once `frames` are accounted for (integrated or dropped), or at the timeout.
  MapperDiagnostics wait_until_accounted(uint64_t frames, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    MapperDiagnostics d;
    do {
      std::this_thread::sleep_for(20ms);
      d = mapper->diagnostics();
      uint64_t dropped = 0;
      for (const auto& [reason, count] : d.dropped) dropped += count;
      if (d.frames_integrated + dropped >= frames) break;
    } while (std::chrono::steady_clock::now() < until);
    return d;
  }

  void TearDown() override {
    client.reset();
    fused_writer.reset();
    pose_writer.reset();
    mapper.reset();
    peer.reset();
  }

  dds::TransportOptions options_;
  std::unique_ptr<MapperComponent> mapper;
  std::unique_ptr<dds::Participant> peer;
  std::unique_ptr<dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType>> fused_writer;
  std::unique_ptr<dds::Writer<msg::PoseStamped, msg::PoseStampedPubSubType>> pose_writer;
  std::unique_ptr<ParameterClient> client;
};

uint64_t count_of(const Counters& c, const std::string& key) {
  const auto it = c.find(key);
  return it == c.end() ? 0 : it->second;
}

TEST(MapperParameters, DefaultsReadOnlyAndTheSaveTrigger) {
  const MapperParameters defaults;
  EXPECT_EQ(std::get<double>(get_mapper_parameter(defaults, "mapper.publish_period_s")), 1.0);
  EXPECT_EQ(std::get<std::string>(get_mapper_parameter(defaults, "topics.octomap")), "glassfuse/octomap");
  EXPECT_EQ(std::get<int64_t>(get_mapper_parameter(defaults, "mapper.stride")), occupancy::OccupancyParams{}.stride);
  // The octree's shape is fixed at start: allowed from the file, refused at runtime.
  const auto started = apply_mapper_parameters(defaults, {{"mapper.resolution_m", 0.1}}, ReadOnly::kAllow);
  EXPECT_EQ(started.occupancy.resolution_m, 0.1);
  EXPECT_THROW(apply_mapper_parameters(defaults, {{"mapper.stride", int64_t{6}}}), ParameterError);
  EXPECT_THROW(apply_mapper_parameters(defaults, {{"mapper.save", true}}), ParameterError);  // no save_path
  EXPECT_THROW(apply_mapper_parameters(defaults, {{"mapper.publish_period_s", 0.0}}), ParameterError);
  EXPECT_THROW(apply_mapper_parameters(defaults, {{"no.such", 1.0}}), ParameterError);
  const auto changed = apply_mapper_parameters(defaults, {{"mapper.max_pose_age_s", 0.25}});
  EXPECT_EQ(changed_mapper_parameters(defaults, changed), std::vector<std::string>{"mapper.max_pose_age_s"});
}

TEST_F(MapperTest, FrameWithoutPoseIsSkippedAndCounted) {
  start(178);
  send(10 * kSecond, 1);
  ASSERT_EQ(wait_until_accounted(1, 5s).frames_integrated, 1u);
  send(20 * kSecond, 2, false);  // the only pose is 10 s older than this frame
  const auto d = wait_until_accounted(2, 5s);
  EXPECT_EQ(d.frames_in, 2u);
  EXPECT_EQ(d.frames_integrated, 1u);
  EXPECT_EQ(count_of(d.dropped, "no_pose"), 1u);
  EXPECT_GT(d.occupied_cells, 1000u);  // the wall: 160 x 120 rays ending on a 5 cm grid at 2 m
}

TEST_F(MapperTest, PublishedOctreeReadsBackToTheMappersCells) {
  start(179, {{"mapper.publish_period_s", 0.1}});
  Inbox<msg::OctomapBinary> maps;
  OctomapReader reader(*peer, mapper->topic(mapper->parameters().octomap_topic), "octomap_reader",
                       [&maps](msg::OctomapBinary&& m) { maps.push(std::move(m)); });
  send(10 * kSecond, 1);
  ASSERT_EQ(wait_until_accounted(1, 5s).frames_integrated, 1u);
  // The first publication may be the empty map of the start; wait for the one stamped by the frame.
  const auto until = std::chrono::steady_clock::now() + 5s;
  std::optional<msg::OctomapBinary> published;
  while (!published && std::chrono::steady_clock::now() < until) {
    maps.wait_for(maps.messages().size() + 1, 200ms);
    for (const auto& m : maps.messages()) {
      if (msg_conversion::to_nanoseconds(m.header().stamp()) == 10 * kSecond) published = m;
    }
  }
  ASSERT_TRUE(published) << "no OctomapBinary of the frame";
  EXPECT_TRUE(published->binary());
  EXPECT_EQ(published->id(), "OcTree");
  EXPECT_EQ(published->header().frame_id(), "world");
  EXPECT_DOUBLE_EQ(published->resolution(), 0.05);
  const auto tree = read_tree(*published);
  ASSERT_TRUE(tree) << "octomap::OcTree::readBinaryData refused the message's data";
  const auto from_message = occupied_keys(*tree);
  const auto from_mapper = keys_of(mapper->occupied_cells(), *tree);
  EXPECT_GT(from_mapper.size(), 1000u);
  EXPECT_EQ(from_message, from_mapper);
  EXPECT_TRUE(tree->isNodeOccupied(tree->search(0.0, 0.0, 2.0)));  // straight ahead on the wall
  const auto* free_cell = tree->search(0.0, 0.0, 1.0);
  ASSERT_NE(free_cell, nullptr);
  EXPECT_FALSE(tree->isNodeOccupied(free_cell));  // the ray to it is free space
}

TEST_F(MapperTest, LateJoiningSubscriberReceivesTheLastMap) {
  start(181, {{"mapper.publish_period_s", 0.1}});
  send(10 * kSecond, 1);
  ASSERT_EQ(wait_until_accounted(1, 5s).frames_integrated, 1u);
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (mapper->diagnostics().publications < 2 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
  ASSERT_GE(mapper->diagnostics().publications, 2u);  // the empty map of the start, then the frame's
  // A viewer of its own that starts after both went out.
  dds::Participant late(options_);
  Inbox<msg::OctomapBinary> maps;
  OctomapReader reader(late, mapper->topic(mapper->parameters().octomap_topic), "octomap_reader",
                       [&maps](msg::OctomapBinary&& m) { maps.push(std::move(m)); });
  ASSERT_EQ(maps.wait_for(1, 5s), 1u);
  std::this_thread::sleep_for(200ms);  // anything older would have come with it
  const auto received = maps.messages();
  ASSERT_EQ(received.size(), 1u);  // KEEP_LAST 1: the last map only
  EXPECT_EQ(received[0].header().seq(), 2u);
  EXPECT_EQ(std::string(received[0].data().begin(), received[0].data().end()), mapper->binary_data());
}

TEST_F(MapperTest, ParamSetSaveWritesTheTreeAndResets) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("glassfuse_mapper_" + std::to_string(::getpid()) + ".bt")).string();
  std::filesystem::remove(path);
  start(182, {{"mapper.save_path", path}});
  send(10 * kSecond, 1);
  ASSERT_EQ(wait_until_accounted(1, 5s).frames_integrated, 1u);
  // The path is a start-up option: a remote caller cannot point the save at a file of its choosing.
  const std::string elsewhere = path + ".elsewhere";
  auto reply = client->set({{"mapper.save_path", elsewhere}, {"mapper.save", true}}, 5s);
  EXPECT_FALSE(reply.successful());
  EXPECT_EQ(reply.reason().find(elsewhere), std::string::npos) << reply.reason();
  EXPECT_FALSE(std::filesystem::exists(elsewhere));
  reply = client->set({{"mapper.save", true}}, 5s);
  ASSERT_TRUE(reply.successful()) << reply.reason();
  ASSERT_TRUE(std::filesystem::exists(path));
  octomap::OcTree saved(0.05);
  ASSERT_TRUE(saved.readBinary(path));
  EXPECT_EQ(occupied_keys(saved), keys_of(mapper->occupied_cells(), saved));
  EXPECT_FALSE(std::get<bool>(get_mapper_parameter(mapper->parameters(), "mapper.save")));  // a trigger
  EXPECT_EQ(mapper->diagnostics().saves, 1u);
  reply = client->set({{"mapper.resolution_m", 0.1}}, 5s);
  EXPECT_FALSE(reply.successful());  // read-only at runtime
  EXPECT_NE(reply.reason().find("read-only"), std::string::npos);
  std::filesystem::remove(path);
}

// --ros2: a ROS 2 system's odometry in (geometry_msgs/PoseStamped on rt/tof/pose), the octree out
// as octomap_msgs/Octomap on rt/glassfuse/octomap, beside glassfuse's own OctomapBinary.
class MapperRos2Test : public MapperTest {
 protected:
  using Ros2PoseWriter = dds::Writer<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>;
  using Ros2OctomapReader = dds::Reader<octomap_msgs::msg::Octomap, octomap_msgs::msg::OctomapPubSubType>;

  void start_ros2(int domain) {
    start(domain, {{"mapper.publish_period_s", 0.1}}, MapperRos2Topics{});
    // As a ROS 2 odometry publisher with SensorDataQoS, and a viewer of the octree.
    ros2_pose_writer = std::make_unique<Ros2PoseWriter>(*peer, ros::ros2_dds_topic(MapperRos2Topics{}.pose), "ros2_sensor_writer");
    octomaps = std::make_unique<Ros2OctomapReader>(*peer, ros::ros2_dds_topic(MapperRos2Topics{}.octomap), "octomap_reader",
                                                   [this](octomap_msgs::msg::Octomap&& m) { received.push(std::move(m)); });
    ASSERT_TRUE(mapper->wait_for_ros2_peers(1, 1, 5000));
  }

  // The camera flying along x, 0.1 m a frame, a wall 2 m ahead: the pose on ROS 2's topic, then the
  // frame, one at a time (none superseded, every one moves the map).
  void fly(int frames) {
    for (int i = 0; i < frames; ++i) {
      const int64_t stamp = (10 + i) * kSecond / 10;
      ASSERT_TRUE(ros2_pose_writer->write(ros::pose_of(pose_at(stamp, 0.1 * i))));
      std::this_thread::sleep_for(5ms);
      ASSERT_TRUE(fused_writer->write(wall_frame(stamp, static_cast<uint64_t>(i + 1))));
      wait_until_accounted(static_cast<uint64_t>(i + 1), 5s);
    }
  }

  void TearDown() override {
    octomaps.reset();
    ros2_pose_writer.reset();
    MapperTest::TearDown();
  }

  std::unique_ptr<Ros2PoseWriter> ros2_pose_writer;
  Inbox<octomap_msgs::msg::Octomap> received;
  std::unique_ptr<Ros2OctomapReader> octomaps;
};

TEST_F(MapperRos2Test, ShortFlightPublishesOctomapMsgsThatReadBackToTheMappersTree) {
  start_ros2(176);
  constexpr int kFrames = 5;
  fly(kFrames);
  const MapperDiagnostics d = mapper->diagnostics();
  ASSERT_EQ(d.frames_integrated, static_cast<uint64_t>(kFrames)) << "poses from the ROS 2 topic";
  // The publication of the last frame's map: stamped with its stamp.
  const int64_t last_stamp = (10 + kFrames - 1) * kSecond / 10;
  const auto until = std::chrono::steady_clock::now() + 5s;
  std::optional<octomap_msgs::msg::Octomap> last;
  while (!last && std::chrono::steady_clock::now() < until) {
    received.wait_for(received.messages().size() + 1, 200ms);
    for (const auto& m : received.messages()) {
      const int64_t stamp = int64_t{m.header().stamp().sec()} * kSecond + m.header().stamp().nanosec();
      if (stamp == last_stamp) last = m;
    }
  }
  ASSERT_TRUE(last) << "no octomap_msgs/Octomap of the last frame (" << received.messages().size() << " received)";
  const MapperDiagnostics after = mapper->diagnostics();
  EXPECT_GE(after.ros2_publications, 2u);  // the empty start map, then the flight's
  // Every publication on both topics, the empty map of the start included (the ROS 2 writer exists
  // before the worker that publishes it).
  EXPECT_EQ(after.ros2_publications, after.publications);
  EXPECT_TRUE(last->binary());
  EXPECT_EQ(last->id(), "OcTree");
  EXPECT_EQ(last->header().frame_id(), "world");
  EXPECT_DOUBLE_EQ(last->resolution(), 0.05);
  std::cout << "[mapper --ros2] " << received.messages().size() << " Octomap messages, the last " << last->data().size()
            << " B, " << mapper->diagnostics().occupied_cells << " occupied cells in the mapper's tree" << std::endl;
  // As octomap_msgs::binaryMsgToMap reads it: OcTree::readBinaryData over the message's bytes.
  octomap::OcTree tree(last->resolution());
  std::istringstream in(std::string(reinterpret_cast<const char*>(last->data().data()), last->data().size()));
  ASSERT_TRUE(tree.readBinaryData(in)) << "octomap::OcTree::readBinaryData refused the message's data";
  const auto from_message = occupied_keys(tree);
  const auto from_mapper = keys_of(mapper->occupied_cells(), tree);
  EXPECT_GT(from_mapper.size(), 1000u);
  EXPECT_EQ(from_message.size(), mapper->diagnostics().occupied_cells);
  EXPECT_EQ(from_message, from_mapper);
  // The same bytes as glassfuse's own OctomapBinary carries.
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(last->data().data()), last->data().size()), mapper->binary_data());
  // The flight moved 0.4 m along x: the wall's cells reach past x = 0.4 m.
  EXPECT_TRUE(tree.isNodeOccupied(tree.search(0.0, 0.0, 2.0)));
  EXPECT_TRUE(tree.isNodeOccupied(tree.search(0.4 + 0.9, 0.0, 2.0)));
}

TEST_F(MapperRos2Test, GlassfusesOwnPoseTopicIsNotReadOnTheRos2Wire) {
  start_ros2(177);
  // Only glassfuse's pose topic carries a pose: with --ros2 the mapper does not read it, so the
  // frame has none (a pose taken from two topics would interleave two odometries).
  send(10 * kSecond, 1);
  const MapperDiagnostics d = wait_until_accounted(1, 5s);
  EXPECT_EQ(count_of(d.dropped, "no_pose"), 1u);
  EXPECT_EQ(d.frames_integrated, 0u);
}

TEST(MapperRos2Topics, BadOrCollidingNamesAreRefusedBeforeAnythingStarts) {
  EXPECT_NO_THROW(check_mapper_ros2_topics(MapperRos2Topics{}, "drone1"));
  EXPECT_THROW(check_mapper_ros2_topics({"/tof/pose", "/glassfuse//octomap"}, ""), ros::TopicNameError);
  EXPECT_THROW(check_mapper_ros2_topics({"/tof/pose", "/tof/pose"}, ""), ros::TopicNameError);
  EXPECT_THROW(check_mapper_ros2_topics({"pose", "/drone1/pose"}, "drone1"), ros::TopicNameError);  // one topic
  MapperOptions options;
  options.transport = loopback_options(176);
  options.ros2 = MapperRos2Topics{"/tof/pose", "/2bad"};
  EXPECT_THROW(MapperComponent{options}, ros::TopicNameError);
}

}  // namespace
}  // namespace glassfuse::test
