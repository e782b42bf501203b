// `record --mcap`'s recorder over loopback DDS: what was published comes out of the MCAP file as
// ROS 2 messages, checked with our reader and with the independent one (tools/mcap-check).
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <thread>

#include "DepthFramePubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "DiagnosticsPubSubTypes.h"
#include "GlassMapPubSubTypes.h"
#include "OctomapBinaryPubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "RangePubSubTypes.h"
#include "dds/loopback.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/dds_tools/mcap_recorder.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"
#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/ros/glassfuse_messages.hpp"
#include "glassfuse_msgs_GlassDetectionsPubSubTypes.h"
#include "ros_test_data.hpp"
#include "sensor_msgs_CameraInfoPubSubTypes.h"
#include "sensor_msgs_ImagePubSubTypes.h"
#include "sensor_msgs_RangePubSubTypes.h"

namespace glassfuse {
namespace {

constexpr int kDomain = 121;  // this test's own
constexpr int kFrames = 6;

cv::Mat frame_depth(int i) {
  cv::Mat mm(48, 64, CV_16UC1);
  for (int y = 0; y < mm.rows; ++y) {
    for (int x = 0; x < mm.cols; ++x) mm.at<uint16_t>(y, x) = static_cast<uint16_t>(1000 + 3 * x + 5 * y + 17 * i);
  }
  return mm;
}

msg::FusedDepth fused_of(const msg::DepthFrame& frame, int i) {
  msg::FusedDepth out;
  out.header(frame.header());
  out.width(64);
  out.height(48);
  out.encoding("16UC1");
  out.step(128);
  out.depth(frame.data());
  out.glass_mask(std::vector<uint8_t>(64 * 48, static_cast<uint8_t>(i % 2 ? 255 : 0)));
  return out;
}

// Waits (bounded) for every frame to arrive, closes the file, and checks the counts.
void close_after_every_frame(dds_tools::McapRecorder& recorder) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((recorder.depth_frames() < kFrames || recorder.ranges() < kFrames || recorder.fused_frames() < kFrames) &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  recorder.close();
  EXPECT_EQ(recorder.depth_frames(), static_cast<size_t>(kFrames));
  EXPECT_EQ(recorder.ranges(), static_cast<size_t>(kFrames));
  EXPECT_EQ(recorder.fused_frames(), static_cast<size_t>(kFrames));
}

// Every one of the kFrames frames on each of the seven topics (the five images and ranges, the
// detections and the sonar cone), with its pixels and stamp.
void expect_every_frame_in(const std::string& path, int64_t t0) {
  auto bag = ros::open_bag(path);
  std::map<std::string, int> per_topic;
  ros::BagMessage m;
  while (bag->next(m)) {
    const int n = per_topic[m.topic->name]++;
    if (m.topic->name == "/tof/depth/image_raw") {
      sensor_msgs::msg::Image image;
      ros::decode(m.data, m.topic->serialization, image);
      ros::DepthConversionStats stats;
      EXPECT_EQ(cv::countNonZero(ros::depth_to_millimetres(image, stats) != frame_depth(n)), 0) << "frame " << n;
      EXPECT_EQ(ros::to_nanoseconds(image.header().stamp()), t0 + n * 100000000LL);
    } else if (m.topic->name == "/tof/depth/camera_info") {
      sensor_msgs::msg::CameraInfo info;
      ros::decode(m.data, m.topic->serialization, info);
      EXPECT_DOUBLE_EQ(info.k()[0], 50.0);
      EXPECT_DOUBLE_EQ(info.k()[5], 24.0);
    } else if (m.topic->name == "/sonar/range") {
      sensor_msgs::msg::Range r;
      ros::decode(m.data, m.topic->serialization, r);
      EXPECT_FLOAT_EQ(r.range(), 1.0f + 0.1f * n);
    } else if (m.topic->name == "/glassfuse/glass_mask") {
      sensor_msgs::msg::Image mask;
      ros::decode(m.data, m.topic->serialization, mask);
      EXPECT_EQ(mask.encoding(), "mono8");
      EXPECT_EQ(mask.data().at(100), n % 2 ? 255 : 0);
    }
  }
  EXPECT_EQ(per_topic.size(), 7u);
  EXPECT_EQ(per_topic.count("/sonar/cone"), 1u);
  EXPECT_EQ(per_topic.count("/glassfuse/detections"), 1u);
  for (const auto& [topic, n] : per_topic) EXPECT_EQ(n, kFrames) << topic;
}

// glassfuse's three native topics written on one participant, recorded into `path` on another,
// both sides matched before anything is sent.
struct NativeRig {
  NativeRig(int domain, const std::string& path, ros::McapCompression compression)
      : sender(test::loopback_options(domain)), receiver(test::loopback_options(domain)),
        depth(sender, "glassfuse/depth", "depth_writer"), range(sender, "glassfuse/range", "range_writer"),
        fused(sender, "glassfuse/fused_depth", "fused_writer"),
        recorder(receiver, {"glassfuse/depth", "glassfuse/range", "glassfuse/fused_depth"}, path, compression) {}
  bool matched() {
    const auto five = std::chrono::seconds(5);
    return depth.wait_for_readers(1, five) && range.wait_for_readers(1, five) && fused.wait_for_readers(1, five) &&
           recorder.wait_for_publishers(five);
  }
  dds::Participant sender, receiver;
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth;
  dds::Writer<msg::Range, msg::RangePubSubType> range;
  dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType> fused;
  dds_tools::McapRecorder recorder;
};

TEST(McapRecorder, WritesEveryPublishedInputAndOutputAsRos2Messages) {
  const auto dir = test::scratch_dir("mcap_recorder");
  const std::string path = (dir / "live.mcap").string();
  NativeRig rig(kDomain, path, ros::McapCompression::lz4);
  ASSERT_TRUE(rig.matched());
  auto& depth = rig.depth;
  auto& range = rig.range;
  auto& fused = rig.fused;
  auto& recorder = rig.recorder;

  const int64_t t0 = 1700000000000000000LL;
  for (int i = 0; i < kFrames; ++i) {
    const int64_t stamp = t0 + i * 100000000LL;
    msg::DepthFrame frame;
    msg_conversion::fill_depth_frame(frame_depth(i), CameraIntrinsics{50, 51, 32, 24}, stamp, i, "tof", frame);
    depth.write(frame);
    msg::Range r;
    r.header().stamp(msg_conversion::to_time(stamp));
    r.min_range(0.15f);
    r.max_range(6.45f);
    r.field_of_view(0.35f);
    r.range(1.0f + 0.1f * i);
    range.write(r);
    const msg::FusedDepth out = fused_of(frame, i);
    fused.write(out);
    // The fused writer keeps the last 2 (the node's QoS): on a loaded machine a third write could
    // replace a sample the recorder has not acknowledged yet (a CTest run lost 4 of 10 so).
    EXPECT_TRUE(fused.wait_for_acknowledgments(std::chrono::seconds(5))) << "frame " << i;
    std::this_thread::sleep_for(std::chrono::milliseconds(30));  // well inside the depth deadline
  }
  close_after_every_frame(recorder);
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));

  expect_every_frame_in(path, t0);

  // The independent reader decodes every message from its schema: 7 topics x kFrames, plus the summary line.
  std::string out;
  REQUIRE_MCAP_CHECK("read '" + path + "'", out);
  const auto rows = test::lines(out);
  ASSERT_EQ(rows.size(), 7u * kFrames + 1) << out.substr(0, 500);
  EXPECT_NE(rows[0].find("\"messages\":\"" + std::to_string(7 * kFrames) + "\""), std::string::npos) << rows[0];
  EXPECT_NE(rows[0].find("\"empty_channels\":[]"), std::string::npos) << rows[0];
  EXPECT_NE(out.find("\"encoding\":\"mono8\""), std::string::npos);
}

// A frame's amplitude plane goes to its own topic as sensor_msgs/Image mono16, pixel for pixel;
// frames without one add nothing there.
TEST(McapRecorder, WritesEachFramesAmplitudeOnItsOwnTopic) {
  constexpr int kAmplitudeDomain = 228;  // this test's own
  const auto dir = test::scratch_dir("mcap_recorder_amplitude");
  const std::string path = (dir / "live.mcap").string();
  NativeRig rig(kAmplitudeDomain, path, ros::McapCompression::zstd);
  ASSERT_TRUE(rig.matched());
  auto& recorder = rig.recorder;
  const auto amplitude_of = [](int i) { return cv::Mat(48, 64, CV_16UC1, cv::Scalar(2000 + i)); };
  for (int i = 0; i < 3; ++i) {
    msg::DepthFrame frame;
    msg_conversion::fill_depth_frame(frame_depth(i), CameraIntrinsics{50, 51, 32, 24}, 1000 + i, i, "tof", frame,
                                     i == 1 ? cv::Mat() : amplitude_of(i));
    ASSERT_TRUE(rig.depth.write(frame));
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (recorder.depth_frames() < 3 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  recorder.close();
  EXPECT_EQ(recorder.depth_frames(), 3u);
  EXPECT_EQ(recorder.amplitude_frames(), 2u);
  auto bag = ros::open_bag(path);
  std::vector<int64_t> stamps;
  ros::BagMessage m;
  while (bag->next(m)) {
    if (m.topic->name != "/tof/amplitude/image_raw") continue;
    sensor_msgs::msg::Image image;
    ros::decode(m.data, m.topic->serialization, image);
    EXPECT_EQ(image.encoding(), "mono16");
    const int64_t stamp = ros::to_nanoseconds(image.header().stamp());
    stamps.push_back(stamp);
    EXPECT_EQ(cv::countNonZero(ros::amplitude_of(image) != amplitude_of(static_cast<int>(stamp - 1000))), 0);
  }
  EXPECT_EQ(stamps, (std::vector<int64_t>{1000, 1002}));
  // Depth frames only: no channel for the range, fused depth, mask or detections nobody sent.
  std::vector<std::string> topics;
  auto listed = ros::open_bag(path);
  for (const auto& t : listed->topics()) topics.push_back(t.name);
  std::sort(topics.begin(), topics.end());
  EXPECT_EQ(topics, (std::vector<std::string>{"/tof/amplitude/image_raw", "/tof/depth/camera_info", "/tof/depth/image_raw"}));
}

// The scene beside the images: each pose as a /tf transform world -> tof, each GlassMap as the pane
// map's markers, each frame's detections; checked by the independent reader.
TEST(McapRecorder, WritesPosesAsTransformsAndTheMapAsMarkers) {
  constexpr int kSceneDomain = 107;  // this test's own
  const auto dir = test::scratch_dir("mcap_recorder_scene");
  const std::string path = (dir / "live.mcap").string();
  dds::Participant sender(test::loopback_options(kSceneDomain));
  dds::Participant receiver(test::loopback_options(kSceneDomain));
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth(sender, "glassfuse/depth", "depth_writer");
  dds::Writer<msg::Range, msg::RangePubSubType> range(sender, "glassfuse/range", "range_writer");
  dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType> fused(sender, "glassfuse/fused_depth", "fused_writer");
  dds::Writer<msg::PoseStamped, msg::PoseStampedPubSubType> pose(sender, "glassfuse/pose", "pose_writer");
  dds::Writer<msg::GlassMap, msg::GlassMapPubSubType> map(sender, "glassfuse/map", "map_writer");
  dds::Writer<msg::OctomapBinary, msg::OctomapBinaryPubSubType> octomap(sender, "glassfuse/octomap", "octomap_writer");
  dds::Writer<msg::Diagnostics, msg::DiagnosticsPubSubType> diagnostics(sender, "glassfuse/diagnostics", "service_writer");
  dds_tools::McapRecorderTopics topics{"glassfuse/depth", "glassfuse/range", "glassfuse/fused_depth"};
  topics.pose = "glassfuse/pose";
  topics.map = "glassfuse/map";
  topics.octomap = "glassfuse/octomap";
  topics.diagnostics = "glassfuse/diagnostics";
  dds_tools::McapRecorder recorder(receiver, topics, path, ros::McapCompression::zstd);
  const auto five = std::chrono::seconds(5);
  ASSERT_TRUE(fused.wait_for_readers(1, five) && pose.wait_for_readers(1, five) && map.wait_for_readers(1, five) &&
              octomap.wait_for_readers(1, five) && diagnostics.wait_for_readers(1, five));
  ASSERT_TRUE(recorder.wait_for_publishers(five));  // both sides matched: the first pose is not lost

  const int64_t t0 = 1700000000000000000LL;
  for (int i = 0; i < kFrames; ++i) {
    const int64_t stamp = t0 + i * 100000000LL;
    msg::PoseStamped p;
    p.header().stamp(msg_conversion::to_time(stamp));
    p.header().frame_id("world");
    p.pose().position().x(0.5 * i);
    p.pose().position().y(-0.25);
    p.pose().position().z(1.0 + i);
    p.pose().orientation().w(1);
    msg::DepthFrame frame;
    msg_conversion::fill_depth_frame(frame_depth(i), CameraIntrinsics{50, 51, 32, 24}, stamp, i, "cam_left", frame);
    msg::FusedDepth out = fused_of(frame, i);
    out.detections().resize(static_cast<size_t>(i % 3));  // 0, 1, 2 detections
    for (auto& d : out.detections()) d.track_id(static_cast<uint32_t>(100 + i));
    fused.write(out);
    EXPECT_TRUE(fused.wait_for_acknowledgments(five));
    ASSERT_TRUE(pose.write(p));  // after its frame: the transform's child is the frame's "cam_left"
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  msg::PoseStamped broken;  // refused as the node would, counted, not written
  broken.pose().orientation().w(0);
  ASSERT_TRUE(pose.write(broken));
  msg::GlassMap m;
  m.header().stamp(msg_conversion::to_time(t0 + 500000000LL));
  m.header().frame_id("world");
  for (uint32_t id : {4u, 7u}) {
    msg::MapPane pane;
    pane.id(id);
    pane.observations(10 + id);
    pane.confirmed(true);
    for (const auto& [x, y] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}}) {
      msg::Point v;
      v.x(x + id);
      v.y(y);
      v.z(2.0);
      pane.polygon().push_back(v);
    }
    m.panes().push_back(pane);
  }
  ASSERT_TRUE(map.write(m));
  // The mapper's octree (a wall 2 m ahead), then one whose data is not an octree: counted, not written.
  occupancy::OccupancyMap occupied;
  occupied.integrate(cv::Mat(120, 160, CV_32FC1, cv::Scalar(2.0f)), cv::Mat(), CameraIntrinsics{150, 150, 79.5, 59.5}, CameraPose{});
  msg::OctomapBinary tree;
  tree.header().stamp(msg_conversion::to_time(t0 + 600000000LL));
  tree.binary(true);
  tree.id("OcTree");
  tree.resolution(0.05);
  const std::string bytes = occupied.binary_data();
  tree.data(std::vector<uint8_t>(bytes.begin(), bytes.end()));
  ASSERT_TRUE(octomap.write(tree));
  EXPECT_TRUE(octomap.wait_for_acknowledgments(five));
  tree.data({1, 2, 3});
  ASSERT_TRUE(octomap.write(tree));
  msg::Diagnostics health;
  health.header().stamp(msg_conversion::to_time(t0 + 700000000LL));
  health.node("/glassfuse");
  health.frames_in(6);
  health.frames_out(5);
  msg::Counter late;
  late.reason("queue_full");
  late.count(1);
  health.dropped().push_back(late);
  ASSERT_TRUE(diagnostics.write(health));
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((recorder.fused_frames() < kFrames || recorder.poses() + recorder.poses_refused() < kFrames + 1 ||
          recorder.maps() < 1 || recorder.octomaps() + recorder.octomaps_refused() < 2 ||
          recorder.diagnostics() < 1) &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  recorder.close();
  EXPECT_EQ(recorder.poses(), static_cast<size_t>(kFrames));
  EXPECT_EQ(recorder.poses_refused(), 1u);
  EXPECT_EQ(recorder.maps(), 1u);
  EXPECT_EQ(recorder.octomaps(), 1u);
  EXPECT_EQ(recorder.octomaps_refused(), 1u);

  std::string out;
  REQUIRE_MCAP_CHECK("read '" + path + "'", out);
  const auto rows = test::lines(out);
  ASSERT_FALSE(rows.empty());
  EXPECT_NE(rows[0].find("\"empty_channels\":[]"), std::string::npos) << rows[0];
  // fused, mask, detections, /tf, pane map, octomap, occupancy markers, diagnostics
  EXPECT_NE(rows[0].find("\"channels\":8"), std::string::npos) << rows[0];
  EXPECT_NE(out.find("\"status\":[{\"level\":1,\"name\":\"/glassfuse\",\"message\":\"6 frames in, 5 out, 1 dropped, refused or late\""),
            std::string::npos) << out.substr(out.find("/diagnostics"), 400);
  EXPECT_NE(out.find("{\"key\":\"dropped.queue_full\",\"value\":\"1\"}"), std::string::npos);
  int transforms = 0, maps = 0, detections = 0, voxel_markers = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const std::string& r = rows[i];
    if (r.find("\"topic\":\"/tf\"") != std::string::npos) {
      std::ostringstream want;
      want << "\"child_frame_id\":\"cam_left\",\"transform\":{\"translation\":{\"x\":" << 0.5 * transforms
           << ",\"y\":-0.25,\"z\":" << 1 + transforms << "}";
      EXPECT_NE(r.find(want.str()), std::string::npos) << r << " wanted " << want.str();
      ++transforms;
    } else if (r.find("\"topic\":\"/glassfuse/pane_map\"") != std::string::npos) {
      EXPECT_NE(r.find("\"text\":\"pane 4\\n14 obs\\nflight\""), std::string::npos) << r;
      EXPECT_NE(r.find("\"text\":\"pane 7\\n17 obs\\nflight\""), std::string::npos) << r;
      EXPECT_NE(r.find("{\"x\":7,\"y\":0,\"z\":2},{\"x\":8,\"y\":0,\"z\":2},{\"x\":8,\"y\":1,\"z\":2}"), std::string::npos) << r;
      ++maps;
    } else if (r.find("\"topic\":\"/glassfuse/occupancy\"") != std::string::npos) {
      const size_t points = r.rfind("\"points\":[");  // the CUBE_LIST, after the DELETEALL
      size_t cubes = 0;
      for (size_t at = r.find("{\"x\":", points); at != std::string::npos && at < r.find(']', points); at = r.find("{\"x\":", at + 1)) ++cubes;
      EXPECT_EQ(cubes, occupied.occupied_count());
      ++voxel_markers;
    } else if (r.find("\"topic\":\"/glassfuse/detections\"") != std::string::npos) {
      size_t n = 0;
      for (size_t at = r.find("\"track_id\":"); at != std::string::npos; at = r.find("\"track_id\":", at + 1)) ++n;
      EXPECT_EQ(n, static_cast<size_t>(detections % 3)) << r;
      if (n > 0) {
        EXPECT_NE(r.find("\"track_id\":" + std::to_string(100 + detections)), std::string::npos) << r;
      }
      ++detections;
    }
  }
  EXPECT_EQ(transforms, kFrames);
  EXPECT_EQ(maps, 1);
  EXPECT_EQ(voxel_markers, 1);
  EXPECT_EQ(detections, kFrames);
}

// `record --ros2 --mcap`: the same file from the ROS 2 wire, a camera driver's Image + CameraInfo and
// the node's three output topics, joined back by stamp before writing.
TEST(McapRecorder, RecordsTheRos2WireAsTheSameTopics) {
  const auto dir = test::scratch_dir("mcap_recorder_ros2");
  const std::string path = (dir / "live.mcap").string();
  constexpr int kRos2Domain = 192;  // this test's own
  dds::Participant sender(test::loopback_options(kRos2Domain));
  dds::Participant receiver(test::loopback_options(kRos2Domain));
  using ImageWriter = dds::Writer<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType>;
  ImageWriter depth(sender, "rt/tof/depth/image_raw", "ros2_sensor_writer");
  dds::Writer<sensor_msgs::msg::CameraInfo, sensor_msgs::msg::CameraInfoPubSubType> info(sender, "rt/tof/depth/camera_info",
                                                                                         "ros2_sensor_writer");
  dds::Writer<sensor_msgs::msg::Range, sensor_msgs::msg::RangePubSubType> range(sender, "rt/sonar/range", "ros2_sensor_writer");
  ImageWriter fused(sender, "rt/glassfuse/fused_depth", "ros2_output_writer");
  ImageWriter mask(sender, "rt/glassfuse/glass_mask", "ros2_output_writer");
  dds::Writer<glassfuse_msgs::msg::GlassDetections, glassfuse_msgs::msg::GlassDetectionsPubSubType> detections(
      sender, "rt/glassfuse/detections", "ros2_output_writer");
  dds_tools::McapRecorderTopics topics;
  topics.ros2 = ros::Ros2Topics{};
  dds_tools::McapRecorder recorder(receiver, topics, path, ros::McapCompression::zstd);
  ASSERT_TRUE(recorder.wait_for_publishers(std::chrono::seconds(5)));
  for (auto* w : {&depth, &fused, &mask}) ASSERT_TRUE(w->wait_for_readers(1, std::chrono::seconds(5)));
  ASSERT_TRUE(info.wait_for_readers(1, std::chrono::seconds(5)));
  ASSERT_TRUE(range.wait_for_readers(1, std::chrono::seconds(5)));
  ASSERT_TRUE(detections.wait_for_readers(1, std::chrono::seconds(5)));

  const int64_t t0 = 1700000000000000000LL;
  for (int i = 0; i < kFrames; ++i) {
    const int64_t stamp = t0 + i * 100000000LL;
    msg::DepthFrame frame;
    msg_conversion::fill_depth_frame(frame_depth(i), CameraIntrinsics{50, 51, 32, 24}, stamp, i, "tof", frame);
    info.write(ros::camera_info_of(frame));
    depth.write(ros::depth_image_of(frame));
    msg::Range r;
    r.header().stamp(msg_conversion::to_time(stamp));
    r.min_range(0.15f);
    r.max_range(6.45f);
    r.range(1.0f + 0.1f * i);
    range.write(ros::range_of(r));
    const msg::FusedDepth out = fused_of(frame, i);
    detections.write(ros::detections_of(out));  // first: the join completes on whichever part is last
    fused.write(ros::fused_depth_image_of(out));
    mask.write(ros::glass_mask_image_of(out));
    // Reliable KEEP_LAST 2 writers, as above: each frame acknowledged before the next.
    EXPECT_TRUE(detections.wait_for_acknowledgments(std::chrono::seconds(5))) << "detections, frame " << i;
    EXPECT_TRUE(fused.wait_for_acknowledgments(std::chrono::seconds(5))) << "fused depth, frame " << i;
    EXPECT_TRUE(mask.wait_for_acknowledgments(std::chrono::seconds(5))) << "mask, frame " << i;
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  close_after_every_frame(recorder);

  expect_every_frame_in(path, t0);
}

}  // namespace
}  // namespace glassfuse
