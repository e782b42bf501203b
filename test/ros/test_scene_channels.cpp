// The scene channels (src/scene) decoded by an independent reader: written to an MCAP with the
// schemas scene_channel() gives, read back by tools/mcap-check (@foxglove/rosmsg2-serialization)
// and, for the detections, by the fastddsgen type the node publishes on the ROS 2 wire.
#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "glassfuse/ros/mcap_writer.hpp"
#include "glassfuse/ros/ros2_definitions.hpp"
#include "glassfuse/scene/scene_messages.hpp"
#include "glassfuse_msgs_GlassDetections.h"
#include "ros_test_data.hpp"

namespace glassfuse::scene {
namespace {

namespace fs = std::filesystem;

bool scene_has(const std::string& line, const std::string& part) { return line.find(part) != std::string::npos; }

// The lines of ros2/glassfuse_msgs/msg/NAME.msg as fields and constants, comments and blanks dropped.
std::string scene_msg_fields(const std::string& name) {
  std::ifstream in(std::string(GLASSFUSE_SOURCE_DIR) + "/ros2/glassfuse_msgs/msg/" + name + ".msg");
  std::string line, out;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (!line.empty()) out += line + "\n";
  }
  return out;
}

TEST(SceneChannels, DetectionSchemasAreTheShippedMsgFiles) {
  for (const char* name : {"GlassDetection", "GlassDetections"}) {
    const std::string text = ros::ros2msg_definition(std::string("glassfuse_msgs/msg/") + name);
    const std::string own = text.substr(0, text.find("====="));
    EXPECT_EQ(own, scene_msg_fields(name)) << name;
  }
}

TEST(SceneChannels, DetectionsDecodeAsTheNodesRos2Type) {
  FrameDetections f;
  f.stamp_ns = 1700000000123456789LL;
  f.seq = 42;
  f.sonar_used = true;
  f.sonar_range = 1.75f;
  f.processing_us = 3210;
  SceneDetection d;
  d.u = 320.5f;
  d.v = 240.25f;
  d.depth = 1.5f;
  d.normal[2] = -1;
  d.plane_offset = -1.5f;
  d.track_id = 7;
  d.hits = 3;
  d.x_offset = 10;
  d.y_offset = 20;
  d.width = 300;
  d.height = 200;
  d.filled_pixels = 54321;
  d.circularity = 0.9f;
  d.empty_ratio = 0.8f;
  d.source = 1;
  f.detections = {d, d};
  f.detections[1].track_id = 8;
  const SceneMessage m = detections_message(f);
  EXPECT_EQ(m.topic, "/glassfuse/detections");
  EXPECT_EQ(m.schema_name, "glassfuse_msgs/msg/GlassDetections");

  glassfuse_msgs::msg::GlassDetections out;
  std::vector<uint8_t> bytes = m.cdr;
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(bytes.data()), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.read_encapsulation();
  out.deserialize(cdr);
  EXPECT_EQ(cdr.getSerializedDataLength(), bytes.size());  // every byte read, none left over
  EXPECT_EQ(out.header().stamp().sec(), 1700000000);
  EXPECT_EQ(out.header().stamp().nanosec(), 123456789u);
  EXPECT_EQ(out.header().frame_id(), "tof");
  EXPECT_EQ(out.seq(), 42u);
  EXPECT_TRUE(out.sonar_used());
  EXPECT_FLOAT_EQ(out.sonar_range(), 1.75f);
  EXPECT_EQ(out.processing_us(), 3210u);
  ASSERT_EQ(out.detections().size(), 2u);
  const auto& o = out.detections()[0];
  EXPECT_FLOAT_EQ(o.u(), 320.5f);
  EXPECT_FLOAT_EQ(o.v(), 240.25f);
  EXPECT_FLOAT_EQ(o.normal()[2], -1.0f);
  EXPECT_EQ(o.region().x_offset(), 10u);
  EXPECT_EQ(o.region().y_offset(), 20u);
  EXPECT_EQ(o.region().width(), 300u);
  EXPECT_EQ(o.region().height(), 200u);
  EXPECT_EQ(o.filled_pixels(), 54321u);
  EXPECT_FLOAT_EQ(o.empty_ratio(), 0.8f);
  EXPECT_EQ(o.source(), 1);
  EXPECT_EQ(out.detections()[1].track_id(), 8u);
}

TEST(SceneChannels, AnIndependentReaderDecodesEveryChannel) {
  const auto dir = test::scratch_dir("scene_channels");
  const std::string path = (dir / "scene.mcap").string();
  SceneNames names;
  names.camera_frame = "cam_front";  // the names come from the struct, not from constants
  std::vector<SceneMessage> messages;
  CameraPose pose;
  pose.stamp_ns = 2000000000;
  pose.position = Eigen::Vector3d(1.5, -0.25, 3);
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  messages.push_back(transform_message(pose, names));
  ScenePane a, b;
  a.id = 3;
  a.observations = 12;
  a.outline = {{0, 0, 2}, {1, 0, 2}, {1, 1, 2}, {0, 1, 2}};
  b.id = 9;
  b.observations = 2;
  b.confirmed = false;
  b.source = PaneSource::kPrior;
  b.outline = {{0, 0, 4}, {1, 0, 4}, {0, 1, 4}};
  messages.push_back(pane_map_message({a, b}, 2000000000, names));
  messages.push_back(sonar_cone_message(2000000000, 1.25, 0.35, 6.45, names));
  messages.push_back(diagnostics_message({{DiagnosticLevel::kWarn, "glassfuse_node", "2 frames lost", "", {{"frames_in", "100"}}}},
                                         2000000000, names));
  messages.push_back(occupancy_markers_message({{Eigen::Vector3d(0.05, 0.05, 1.05), false}, {Eigen::Vector3d(0.15, 0.05, 1.05), true}},
                                               0.1, 2000000000, names));
  messages.push_back(octomap_message(std::string("\x01\x02\x03", 3), 0.1, 2000000000, names));
  {
    ros::McapWriter mcap(path, ros::McapCompression::none);
    std::map<std::string, uint16_t> channels;
    for (const SceneMessage& m : messages) {
      EXPECT_EQ(scene_channel(m.topic, m.schema_name).schema_text, ros::ros2msg_definition(m.schema_name));
      if (!channels.count(m.topic)) channels[m.topic] = mcap.add_ros2_channel(m.topic, m.schema_name);
      mcap.write(channels[m.topic], static_cast<uint64_t>(m.stamp_ns), static_cast<uint64_t>(m.stamp_ns), m.cdr);
    }
    mcap.close();
  }
  std::string out;
  REQUIRE_MCAP_CHECK("read '" + path + "'", out);
  const auto rows = test::lines(out);
  ASSERT_EQ(rows.size(), messages.size() + 1) << out;
  std::map<std::string, std::string> by_topic;
  for (size_t i = 1; i < rows.size(); ++i) {
    const size_t t = rows[i].find("\"topic\":\"") + 9;
    by_topic[rows[i].substr(t, rows[i].find('"', t) - t)] = rows[i];
  }
  const std::string& tf = by_topic["/tf"];
  EXPECT_TRUE(scene_has(tf, "\"frame_id\":\"world\"},\"child_frame_id\":\"cam_front\"")) << tf;
  EXPECT_TRUE(scene_has(tf, "\"translation\":{\"x\":1.5,\"y\":-0.25,\"z\":3}")) << tf;
  const std::string rotation_key = "\"rotation\":{\"x\":0,\"y\":";
  const size_t rotation = tf.find(rotation_key);
  ASSERT_NE(rotation, std::string::npos) << tf;
  const char* y = tf.c_str() + rotation + rotation_key.size();
  EXPECT_NEAR(std::strtod(y, nullptr), pose.orientation.y(), 1e-15) << tf;
  EXPECT_NEAR(std::strtod(tf.c_str() + tf.find("\"w\":", rotation) + 4, nullptr), pose.orientation.w(), 1e-15) << tf;

  const std::string& map = by_topic["/glassfuse/pane_map"];
  EXPECT_TRUE(scene_has(map, "\"action\":3")) << map.substr(0, 400);  // DELETEALL first
  EXPECT_TRUE(scene_has(map, "\"text\":\"pane 3\\n12 obs\\nflight\"")) << map;
  EXPECT_TRUE(scene_has(map, "\"text\":\"pane 9\\n2 obs (tentative)\\nprior map\"")) << map;
  // Pane 3: a square, two triangles, both windings: 12 points; its label at the centre.
  EXPECT_TRUE(scene_has(map, "\"id\":3,\"type\":11,\"action\":0")) << map;
  EXPECT_TRUE(scene_has(map, "\"points\":[{\"x\":0,\"y\":0,\"z\":2},{\"x\":1,\"y\":0,\"z\":2},{\"x\":1,\"y\":1,\"z\":2},"
                                  "{\"x\":0,\"y\":0,\"z\":2},{\"x\":1,\"y\":1,\"z\":2},{\"x\":1,\"y\":0,\"z\":2},"))
      << map;
  EXPECT_TRUE(scene_has(map, "\"position\":{\"x\":0.5,\"y\":0.5,\"z\":2}")) << map;

  const std::string& cone = by_topic["/sonar/cone"];
  EXPECT_TRUE(scene_has(cone, "\"frame_id\":\"cam_front\"")) << cone.substr(0, 300);
  EXPECT_TRUE(scene_has(cone, "\"z\":1.25")) << cone.substr(0, 600);
  const std::string& diagnostics = by_topic["/diagnostics"];
  EXPECT_TRUE(scene_has(diagnostics, "\"level\":1,\"name\":\"glassfuse_node\",\"message\":\"2 frames lost\"")) << diagnostics;
  EXPECT_TRUE(scene_has(diagnostics, "{\"key\":\"frames_in\",\"value\":\"100\"}")) << diagnostics;
  const std::string& occupancy = by_topic["/glassfuse/occupancy"];
  EXPECT_TRUE(scene_has(occupancy, "\"type\":6")) << occupancy;
  EXPECT_TRUE(scene_has(occupancy, "\"scale\":{\"x\":0.1,\"y\":0.1,\"z\":0.1}")) << occupancy;
  EXPECT_TRUE(scene_has(occupancy, "{\"x\":0.15,\"y\":0.05,\"z\":1.05}")) << occupancy;
  const std::string& octomap = by_topic["/glassfuse/octomap"];
  EXPECT_TRUE(scene_has(octomap, "\"binary\":true,\"id\":\"OcTree\",\"resolution\":0.1,\"data\":[1,2,3]")) << octomap;
}

}  // namespace
}  // namespace glassfuse::scene
