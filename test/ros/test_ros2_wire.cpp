// The ROS 2 wire (docs/ros2.md): ROS 2 topic names, the conversions at the boundary, the join of
// the three output topics, and replay --ros2 -> node --ros2 -> record --ros2 over loopback DDS.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <cstring>
#include <filesystem>
#include <thread>

#include "dds/loopback.hpp"
#include "glassfuse/components/glass_fusion_component.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/dds_tools/dataset_replayer.hpp"
#include "glassfuse/dds_tools/fused_recorder.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/ros/fused_join.hpp"
#include "glassfuse/ros/glassfuse_messages.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/offline.hpp"
#include "component/component_fixture.hpp"
#include "sensor_msgs_CameraInfoPubSubTypes.h"
#include "support/resident_memory.hpp"
#include "sensor_msgs_ImagePubSubTypes.h"

namespace glassfuse {
namespace {

using namespace std::chrono_literals;

// True once `done()` holds, polled every 10 ms for at most `timeout`.
template <class Done>
bool wait_until(Done done, std::chrono::milliseconds timeout = 5s) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
  return done();
}

TEST(Ros2Names, DdsTopicIsRtPlusTheFullyQualifiedName) {
  EXPECT_EQ(ros::ros2_dds_topic("/tof/depth/image_raw"), "rt/tof/depth/image_raw");
  EXPECT_EQ(ros::ros2_dds_topic("/tof/depth/image_raw", "drone1"), "rt/tof/depth/image_raw");  // absolute stays
  EXPECT_EQ(ros::ros2_dds_topic("sonar/range", "drone1"), "rt/drone1/sonar/range");
  EXPECT_EQ(ros::ros2_dds_topic("sonar/range", "/drone1/"), "rt/drone1/sonar/range");
  EXPECT_EQ(ros::ros2_dds_topic("sonar/range"), "rt/sonar/range");
  for (const char* bad : {"", "/a//b", "/a/", "/1st", "/a-b", "/a b"}) {
    EXPECT_THROW(ros::ros2_dds_topic(bad), ros::TopicNameError) << "'" << bad << "'";
  }
  // An output named as an input would feed the node its own output.
  ros::Ros2Topics loop;
  loop.fused = loop.depth;
  try {
    ros::check_topics(loop);
    FAIL() << "accepted";
  } catch (const ros::TopicNameError& e) {
    EXPECT_NE(std::string(e.what()).find("the depth and fused topics are both '/tof/depth/image_raw'"), std::string::npos)
        << e.what();
  }
  ros::Ros2Topics relative;
  relative.depth = "depth";
  relative.mask = "/drone1/depth";  // the same DDS topic once the namespace is applied
  EXPECT_THROW(ros::check_topics(relative, "drone1"), ros::TopicNameError);
  EXPECT_NO_THROW(ros::check_topics(relative, "drone2"));
  EXPECT_NO_THROW(ros::check_topics(ros::Ros2Topics{}));
  try {
    ros::ros2_dds_topic("/tof/depth-image");
    FAIL() << "accepted";
  } catch (const ros::TopicNameError& e) {
    EXPECT_NE(std::string(e.what()).find("character '-'"), std::string::npos) << e.what();
  }
}

sensor_msgs::msg::CameraInfo camera_info(uint32_t width, uint32_t height) {
  sensor_msgs::msg::CameraInfo info;
  info.width(width);
  info.height(height);
  info.k({50, 0, 16, 0, 51, 12, 0, 0, 1});
  return info;
}

TEST(Ros2Conversion, BigEndianDepthIsSwappedAndIntrinsicsComeFromK) {
  sensor_msgs::msg::Image image;
  image.header().stamp().sec(17);
  image.header().stamp().nanosec(5);
  image.header().frame_id("tof");
  image.width(2);
  image.height(1);
  image.encoding("16UC1");
  image.is_bigendian(1);
  image.step(4);
  image.data({0x05, 0xDC, 0x00, 0x00});  // 1500 mm, then no return
  msg::DepthFrame frame;
  ros::depth_frame_from(image, camera_info(2, 1), 7, frame);
  ASSERT_EQ(frame.data().size(), 4u);
  uint16_t first = 0;
  std::memcpy(&first, frame.data().data(), 2);
  EXPECT_EQ(first, 1500);
  EXPECT_EQ(frame.header().seq(), 7u);
  EXPECT_EQ(frame.header().stamp().sec(), 17);
  EXPECT_EQ(frame.header().stamp().nanosec(), 5u);
  EXPECT_FLOAT_EQ(frame.fx(), 50);
  EXPECT_FLOAT_EQ(frame.fy(), 51);
  EXPECT_FLOAT_EQ(frame.cx(), 16);
  EXPECT_FLOAT_EQ(frame.cy(), 12);
  // A CameraInfo of another size, or an uncalibrated one, does not make a frame.
  EXPECT_THROW(ros::depth_frame_from(image, camera_info(640, 480), 8, frame), ros::MessageError);
  sensor_msgs::msg::CameraInfo uncalibrated = camera_info(2, 1);
  uncalibrated.k({0, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_THROW(ros::depth_frame_from(image, uncalibrated, 9, frame), ros::MessageError);
}

msg::FusedDepth fused_frame(uint64_t seq, int64_t stamp_ns) {
  msg::FusedDepth f;
  f.header().stamp().sec(static_cast<int32_t>(stamp_ns / 1000000000));
  f.header().stamp().nanosec(static_cast<uint32_t>(stamp_ns % 1000000000));
  f.header().frame_id("tof");
  f.header().seq(seq);
  f.width(4);
  f.height(2);
  f.encoding("16UC1");
  f.step(8);
  f.depth(std::vector<uint8_t>(16, static_cast<uint8_t>(seq)));
  f.glass_mask({255, 255, 0, 0, 0, 0, 255, 0});
  msg::GlassDetection d;
  d.u(1.5f);
  d.v(0.5f);
  d.depth(2.25f);
  d.normal({0.f, 0.6f, -0.8f});
  d.track_id(3);
  d.hits(4);
  d.region().width(2);
  d.region().height(1);
  d.filled_pixels(3);
  d.source(1);
  f.detections({d});
  f.sonar_used(true);
  f.sonar_range(2.3f);
  f.processing_us(812);
  return f;
}

TEST(FusedJoin, ThePartsMakeTheFrameAgainInAnyOrder) {
  ros::FusedJoin join;
  const msg::FusedDepth a = fused_frame(10, 1000000000LL), b = fused_frame(11, 1100000000LL);
  // b's detections before a's images; each frame completes on its own last part.
  EXPECT_FALSE(join.add_detections(ros::detections_of(b)));
  EXPECT_FALSE(join.add_mask(ros::glass_mask_image_of(a)));
  EXPECT_FALSE(join.add_depth(ros::fused_depth_image_of(b)));
  EXPECT_FALSE(join.add_depth(ros::fused_depth_image_of(a)));
  const auto joined_a = join.add_detections(ros::detections_of(a));
  ASSERT_TRUE(joined_a);
  EXPECT_EQ(*joined_a, a);  // every field, the detections' included
  const auto joined_b = join.add_mask(ros::glass_mask_image_of(b));
  ASSERT_TRUE(joined_b);
  EXPECT_EQ(*joined_b, b);
  EXPECT_EQ(join.incomplete(), 0u);
}

TEST(FusedJoin, AFrameMissingAPartIsGivenUpAndCounted) {
  ros::FusedJoin join(2);
  const msg::FusedDepth lost = fused_frame(1, 100), next = fused_frame(2, 200), last = fused_frame(3, 300);
  join.add_depth(ros::fused_depth_image_of(lost));  // its mask and detections never come
  join.add_depth(ros::fused_depth_image_of(next));
  join.add_depth(ros::fused_depth_image_of(last));  // a third pending frame: the oldest goes
  EXPECT_EQ(join.incomplete(), 1u);
  EXPECT_FALSE(join.add_mask(ros::glass_mask_image_of(lost)));  // too late: not a new frame again
  EXPECT_EQ(join.incomplete(), 1u);
  join.add_mask(ros::glass_mask_image_of(next));
  EXPECT_TRUE(join.add_detections(ros::detections_of(next)));
  // A mask that is not the depth's size is refused and counted, never a crash.
  sensor_msgs::msg::Image small = ros::glass_mask_image_of(last);
  small.width(2);
  join.add_mask(std::move(small));
  EXPECT_FALSE(join.add_detections(ros::detections_of(last)));
  EXPECT_EQ(join.mismatched(), 1u);
  EXPECT_NE(join.last_error().find("mono8 image of the depth's size"), std::string::npos) << join.last_error();
}

// Each DDS test below has a domain of its own (190, 191, 193).
GlassFusionOptions ros2_node_on(dds::Participant& participant) {
  GlassFusionOptions options;
  options.participant = &participant;
  options.ros2 = ros::Ros2Topics{};
  return options;
}

// replay --ros2 -> node --ros2 -> record --ros2, as three processes would be (three participants):
// every frame the node publishes arrives and the recorded masks are the offline run's.
TEST(Ros2Wire, ReplayNodeAndRecordLoseNothingOnTheWireAndMatchTheOfflineRun) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "glassfuse_ros2_wire";
  std::filesystem::remove_all(dir);
  sim::Scenario scenario = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/head_on_clear.yaml");
  scenario.frames = 24;
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
  const io::Dataset dataset = io::Dataset::open((dir / "dataset").string());

  const auto transport = test::loopback_options(190);
  dds::Participant sensors(transport), onboard(transport), ground(transport);
  GlassFusionComponent node(ros2_node_on(onboard));
  dds_tools::FusedSubscriptionOptions source;
  source.ros2 = ros::Ros2Topics{};
  dds_tools::FusedRecorder recorder(ground, source, (dir / "recorded").string());
  ASSERT_TRUE(node.wait_for_peers(0, 1, 5000));
  ASSERT_TRUE(recorder.wait_for_publisher(5s));

  dds_tools::ReplayOptions replay;
  replay.ros2 = ros::Ros2Topics{};
  const auto sent = dds_tools::replay_dataset(sensors, dataset, replay);
  ASSERT_TRUE(sent.subscriber_matched);
  ASSERT_EQ(sent.frames, 24u);
  recorder.wait_for(24, 5s);
  recorder.close();
  // frames_out counts after the publisher's write returns, so the recorder can see a frame first.
  wait_until(
      [&] {
        const DiagnosticsSnapshot now = node.diagnostics();
        return now.frames_out + test::count_of(now.dropped, "superseded") >= 24;
      },
      2s);
  const DiagnosticsSnapshot d = node.diagnostics();
  EXPECT_EQ(d.frames_in, 24u);
  EXPECT_TRUE(d.rejected.empty());
  // Every gap is counted: the frames the node itself dropped (newest wins), which it counts, and
  // what the wire lost, which the recorder reports as missing. On an idle machine neither happens
  // (docs/ros2.md). A saturated machine (ASan, -j2, other builds) can make the pipeline skip a
  // frame, and can starve the recorder's thread for two frames, so that the RELIABLE, KEEP_LAST 2
  // writer (a slow reader never holds the node) replaces a sample it had not delivered.
  const uint64_t superseded = test::count_of(d.dropped, "superseded");
  EXPECT_EQ(d.frames_out + superseded, 24u);
  EXPECT_LE(superseded, 2u);
  ASSERT_LE(recorder.recorded(), d.frames_out);
  const uint64_t lost_on_the_wire = d.frames_out - recorder.recorded();
  EXPECT_LE(lost_on_the_wire, 1u);
  EXPECT_EQ(recorder.loss().missing, superseded + lost_on_the_wire);

  // Frame for frame as `glassfuse process`, when the node ran every frame (a skipped frame changes
  // the tracker's history, so the offline run is no longer its reference) and all were recorded.
  tools::process_dataset(dataset, (dir / "offline").string(), node.parameters().pipeline);
  if (superseded == 0 && lost_on_the_wire == 0) {
    EXPECT_EQ(tools::differing_masks((dir / "recorded").string(), (dir / "offline").string()), 0);
  }
  const tools::Scores s = tools::evaluate(dataset, (dir / "recorded").string(), tools::MissingResults::kCountAsEmpty);
  EXPECT_GT(s.recall, 0.9);  // the pane was found, not merely passed through
}

// Outputs are readable by a subscriber with ROS 2's default QoS (reliable, volatile), as rviz2 and
// `ros2 topic echo` subscribe; images before any CameraInfo, or of another size than it, are
// refused and counted.
TEST(Ros2Wire, DefaultQosSubscriberMatchesAndImagesWithoutFittingCameraInfoAreCounted) {
  dds::Participant onboard(test::loopback_options(191)), viewer(test::loopback_options(191));
  GlassFusionComponent node(ros2_node_on(onboard));
  dds::Reader<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType> rviz(
      viewer, "rt/glassfuse/glass_mask", "ros2_output_reader", [](sensor_msgs::msg::Image&&) {});
  EXPECT_TRUE(rviz.wait_for_writers(1, 5s));

  dds::Writer<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType> camera(viewer, "rt/tof/depth/image_raw",
                                                                                 "ros2_sensor_writer");
  ASSERT_TRUE(camera.wait_for_readers(1, 5s));
  sensor_msgs::msg::Image image;
  image.width(4);
  image.height(2);
  image.encoding("16UC1");
  image.step(8);
  image.data(std::vector<uint8_t>(16, 0));
  ASSERT_TRUE(camera.write(image));
  const auto until = std::chrono::steady_clock::now() + 3s;
  while (node.diagnostics().rejected.count("no_camera_info") == 0 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(10ms);
  }
  // Then a CameraInfo of another size than the images: those are refused as camera_info_size.
  dds::Writer<sensor_msgs::msg::CameraInfo, sensor_msgs::msg::CameraInfoPubSubType> info(
      viewer, "rt/tof/depth/camera_info", "ros2_sensor_writer");
  ASSERT_TRUE(info.wait_for_readers(1, 5s));
  ASSERT_TRUE(info.write(camera_info(640, 480)));
  std::this_thread::sleep_for(100ms);  // the CameraInfo before the image, as a driver sends them
  ASSERT_TRUE(camera.write(image));
  while (node.diagnostics().rejected.count("camera_info_size") == 0 && std::chrono::steady_clock::now() < until + 3s) {
    std::this_thread::sleep_for(10ms);
  }
  const DiagnosticsSnapshot d = node.diagnostics();
  EXPECT_EQ(d.rejected.count("no_camera_info") ? d.rejected.at("no_camera_info") : 0, 1u);
  EXPECT_EQ(d.rejected.count("camera_info_size") ? d.rejected.at("camera_info_size") : 0, 1u);
  EXPECT_EQ(d.frames_in, 2u);
  EXPECT_EQ(d.frames_out, 0u);
}

// As on glassfuse's own topic (test_node_input_limits): an image above input.max_width/max_height
// is refused as too_large before it is copied, and its buffer (the reader's sample) is freed.
TEST(Ros2Wire, AnImageAboveTheSizeLimitIsRefusedAndItsMemoryFreed) {
  dds::Participant onboard(test::loopback_options(193)), camera_side(test::loopback_options(193));
  GlassFusionComponent node(ros2_node_on(onboard));
  dds::Writer<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType> camera(camera_side, "rt/tof/depth/image_raw",
                                                                                 "ros2_sensor_writer");
  dds::Writer<sensor_msgs::msg::CameraInfo, sensor_msgs::msg::CameraInfoPubSubType> info(
      camera_side, "rt/tof/depth/camera_info", "ros2_sensor_writer");
  ASSERT_TRUE(camera.wait_for_readers(1, 5s));
  ASSERT_TRUE(info.wait_for_readers(1, 5s));
  auto vga = [&](int64_t stamp_ns) {
    const msg::DepthFrame frame = test::depth_message(test::pane_frame_mm(), stamp_ns, 0);
    info.write(ros::camera_info_of(frame));
    camera.write(ros::depth_image_of(frame));
  };
  vga(100000000);  // steady state: one VGA frame through every stage
  ASSERT_TRUE(wait_until([&] { return node.diagnostics().frames_out == 1; }));
  [[maybe_unused]] const double steady_mb = test::resident_mb();  // checked outside ASan only, below

  sensor_msgs::msg::Image huge;  // 2048x2048 16UC1: 8 MiB, 4.4x VGA
  huge.width(2048);
  huge.height(2048);
  huge.encoding("16UC1");
  huge.step(4096);
  huge.data(std::vector<uint8_t>(2048u * 4096u, 0x10));
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(camera.write(huge));
    std::this_thread::sleep_for(100ms);
  }
  huge = sensor_msgs::msg::Image{};  // the test's own copy gone; the writer keeps its history
  ASSERT_TRUE(wait_until([&] { return node.diagnostics().rejected.count("too_large") > 0; }));
  vga(200000000);  // a frame within the limits still goes through
  ASSERT_TRUE(wait_until([&] { return node.diagnostics().frames_out == 2; }));
  const DiagnosticsSnapshot d = node.diagnostics();
  EXPECT_GE(d.rejected.at("too_large"), 1u);
  EXPECT_EQ(d.rejected.count("camera_info_size"), 0u);  // refused before the CameraInfo is even looked at
#if !defined(GLASSFUSE_ASAN)
  // The camera writer's history keeps up to five 8 MiB samples, the transport a few payloads; a
  // copied or kept 8 MiB image per reader sample and pipeline buffers for 4 Mpx would be far more.
  EXPECT_LT(test::resident_mb() - steady_mb, 60.0) << "steady " << steady_mb << " MB, now " << test::resident_mb();
#endif
}

}  // namespace
}  // namespace glassfuse
