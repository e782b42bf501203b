// The amplitude image on the ROS 2 wire (docs/ros2.md, "The amplitude image"): the pairing rules by
// stamp without DDS, then node --ros2 fed depth and amplitude on two topics, and replay --ros2 of a
// dataset with an amplitude column (and the native replay of it). Domains 226, 227 and 229 are this
// file's own.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "component/component_fixture.hpp"
#include "glassfuse/components/amplitude_pairing.hpp"
#include "glassfuse/components/ros2_wire.hpp"
#include "glassfuse/dds_tools/dataset_replayer.hpp"
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/ros/glassfuse_messages.hpp"
#include "sensor_msgs_CameraInfoPubSubTypes.h"
#include "sensor_msgs_ImagePubSubTypes.h"

namespace glassfuse {
namespace {

using namespace std::chrono_literals;
using Clock = AmplitudePairing::Clock;

msg::DepthFrame depth_at(int64_t stamp_ns, uint64_t seq) {
  msg::DepthFrame f;
  msg_conversion::fill_depth_frame(cv::Mat(2, 3, CV_16UC1, cv::Scalar(1500)), {50, 51, 1, 1}, stamp_ns, seq, "tof", f);
  return f;
}

sensor_msgs::msg::Image amplitude_at(int64_t stamp_ns, uint16_t value, uint32_t width = 3, uint32_t height = 2) {
  sensor_msgs::msg::Image m = ros::image_message(cv::Mat(static_cast<int>(height), static_cast<int>(width), CV_16UC1,
                                                         cv::Scalar(value)),
                                                 stamp_ns, "tof");
  m.encoding("mono16");
  return m;
}

// What the pairing handed on: seq and the first amplitude value (-1 = none).
struct Handed {
  std::vector<std::pair<uint64_t, int>> frames;
  AmplitudePairing::Deliver deliver() {
    return [this](msg::DepthFrame& f) {
      int value = -1;
      if (f.amplitude().size() >= 2) value = f.amplitude()[0] | (f.amplitude()[1] << 8);
      frames.emplace_back(f.header().seq(), value);
    };
  }
};

TEST(AmplitudePairing, PairsByStampInEitherOrderAndNeverHoldsADepthFramePastItsWait) {
  AmplitudePairing pairing(20ms);
  Handed out;
  const auto deliver = out.deliver();
  const Clock::time_point t0{};
  // The amplitude first: its depth goes on at once, with it.
  sensor_msgs::msg::Image a = amplitude_at(100, 11);
  pairing.amplitude(a, deliver);
  msg::DepthFrame d = depth_at(100, 1);
  pairing.depth(d, true, t0, deliver);
  // The depth first: held, then handed on with its amplitude when it comes.
  d = depth_at(200, 2);
  pairing.depth(d, true, t0, deliver);
  EXPECT_EQ(out.frames.size(), 1u) << "held for its amplitude";
  EXPECT_EQ(pairing.expire(t0 + 19ms, deliver), t0 + 20ms);
  a = amplitude_at(200, 22);
  pairing.amplitude(a, deliver);
  // No amplitude comes: handed on without once the wait is over, not before.
  d = depth_at(300, 3);
  pairing.depth(d, true, t0 + 1s, deliver);
  EXPECT_EQ(pairing.expire(t0 + 1s + 19ms, deliver), t0 + 1s + 20ms);
  EXPECT_EQ(out.frames.size(), 2u);
  EXPECT_EQ(pairing.expire(t0 + 1s + 20ms, deliver), std::nullopt);
  // No amplitude writer matched: at once, and nothing is missing.
  d = depth_at(400, 4);
  pairing.depth(d, false, t0 + 2s, deliver);
  const std::vector<std::pair<uint64_t, int>> expected = {{1, 11}, {2, 22}, {3, -1}, {4, -1}};
  EXPECT_EQ(out.frames, expected);
  EXPECT_EQ(pairing.counts().paired, 2u);
  EXPECT_EQ(pairing.counts().missing, 1u);
  EXPECT_EQ(pairing.counts().unmatched, 0u);
}

TEST(AmplitudePairing, ANewerImageOnEitherTopicReleasesTheHeldFrameAndStaleAmplitudesAreCounted) {
  AmplitudePairing pairing(1h);  // only the topics' order releases a frame here
  Handed out;
  const auto deliver = out.deliver();
  msg::DepthFrame d = depth_at(100, 1);
  pairing.depth(d, true, Clock::time_point{}, deliver);
  d = depth_at(200, 2);  // frame 1's amplitude was lost: a newer depth frame sends it on without
  pairing.depth(d, true, Clock::time_point{}, deliver);
  sensor_msgs::msg::Image a = amplitude_at(300, 33);  // newer than frame 2: its amplitude was lost too
  pairing.amplitude(a, deliver);
  a = amplitude_at(250, 25);  // an amplitude whose depth never comes
  pairing.amplitude(a, deliver);
  d = depth_at(300, 3);  // pairs with the stored 300; the stored 250 is older: never taken
  pairing.depth(d, true, Clock::time_point{}, deliver);
  const std::vector<std::pair<uint64_t, int>> expected = {{1, -1}, {2, -1}, {3, 33}};
  EXPECT_EQ(out.frames, expected);
  EXPECT_EQ(pairing.counts().paired, 1u);
  EXPECT_EQ(pairing.counts().missing, 2u);
  EXPECT_EQ(pairing.counts().unmatched, 1u);
  // The store keeps `keep` images; an older one goes when it is full.
  AmplitudePairing small(1h, 2);
  for (int64_t stamp : {10, 20, 30}) {
    a = amplitude_at(stamp, 1);
    small.amplitude(a, deliver);
  }
  EXPECT_EQ(small.counts().unmatched, 1u);
}

TEST(Ros2Conversion, AmplitudeImageBecomesTheFramesPlaneBigEndianSwapped) {
  msg::DepthFrame frame = depth_at(5, 1);
  sensor_msgs::msg::Image image = amplitude_at(5, 0);
  image.is_bigendian(1);
  image.data()[0] = 0x12;
  image.data()[1] = 0x34;
  ros::attach_amplitude(image, frame);
  EXPECT_EQ(frame.amplitude_encoding(), "mono16");
  EXPECT_EQ(frame.amplitude_step(), 6u);
  ASSERT_EQ(frame.amplitude().size(), 12u);
  EXPECT_EQ(frame.amplitude()[0], 0x34);  // 0x1234 little-endian
  EXPECT_EQ(frame.amplitude()[1], 0x12);
  sensor_msgs::msg::Image back;
  ASSERT_TRUE(ros::fill_amplitude_image(frame, back));
  EXPECT_EQ(back.encoding(), "mono16");
  EXPECT_EQ(back.data(), frame.amplitude());
  // A reused frame refilled from a depth image loses the last frame's amplitude.
  ros::depth_frame_from(ros::depth_image_of(depth_at(6, 2)), CameraIntrinsics{50, 51, 1, 1}, 2, frame);
  EXPECT_TRUE(frame.amplitude().empty());
  EXPECT_FALSE(ros::fill_amplitude_image(frame, back));
}

// node --ros2 with a camera publishing depth, CameraInfo and amplitude on three topics.
TEST(Ros2Wire, TheNodePairsDepthAndAmplitudeByStampAndGoesOnWithoutOneThatNeverComes) {
  dds::Participant onboard(test::loopback_options(226)), camera_side(test::loopback_options(226));
  GlassFusionOptions options;
  options.participant = &onboard;
  options.ros2 = ros::Ros2Topics{};
  // Longer than the 20 ms default: on CI's loaded machine the amplitude written 50 ms before its
  // depth reached the node more than 20 ms after it. What is tested is the pairing, not the wait.
  options.ros2_amplitude_wait = 1s;
  GlassFusionComponent node(options);
  using ImageWriter = dds::Writer<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType>;
  ImageWriter camera(camera_side, "rt/tof/depth/image_raw", "ros2_sensor_writer");
  ImageWriter amplitude(camera_side, "rt/tof/amplitude/image_raw", "ros2_sensor_writer");
  dds::Writer<sensor_msgs::msg::CameraInfo, sensor_msgs::msg::CameraInfoPubSubType> info(
      camera_side, "rt/tof/depth/camera_info", "ros2_sensor_writer");
  ASSERT_TRUE(camera.wait_for_readers(1, 5s));
  ASSERT_TRUE(amplitude.wait_for_readers(1, 5s));
  ASSERT_TRUE(info.wait_for_readers(1, 5s));
  const cv::Mat depth = test::pane_frame_mm();
  const msg::DepthFrame first = test::depth_message(depth, 100'000'000, 0);
  ASSERT_TRUE(info.write(ros::camera_info_of(first)));
  std::this_thread::sleep_for(100ms);  // the CameraInfo first, as a driver sends it
  const auto frames_out = [&](uint64_t n) {
    const auto until = std::chrono::steady_clock::now() + 5s;
    while (node.diagnostics().frames_out < n && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
    return node.diagnostics().frames_out;
  };
  const auto vga_amplitude = [](int64_t stamp_ns) { return amplitude_at(stamp_ns, 900, 640, 480); };
  // 1: depth, then its amplitude (the node holds the depth for it).
  ASSERT_TRUE(camera.write(ros::depth_image_of(first)));
  ASSERT_TRUE(amplitude.write(vga_amplitude(100'000'000)));
  ASSERT_EQ(frames_out(1), 1u);
  // 2: the amplitude first.
  ASSERT_TRUE(amplitude.write(vga_amplitude(200'000'000)));
  std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(camera.write(ros::depth_image_of(test::depth_message(depth, 200'000'000, 0))));
  ASSERT_EQ(frames_out(2), 2u);
  // 3: no amplitude of its stamp ever comes: processed from depth alone after the wait.
  ASSERT_TRUE(camera.write(ros::depth_image_of(test::depth_message(depth, 300'000'000, 0))));
  ASSERT_EQ(frames_out(3), 3u);
  // An amplitude not of the camera's size is refused before pairing; its depth goes on without.
  ASSERT_TRUE(amplitude.write(amplitude_at(400'000'000, 900, 320, 240)));
  std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(camera.write(ros::depth_image_of(test::depth_message(depth, 400'000'000, 0))));
  ASSERT_EQ(frames_out(4), 4u);
  const DiagnosticsSnapshot d = node.diagnostics();
  EXPECT_EQ(d.frames_in, 4u);
  EXPECT_EQ(test::count_of(d.conditions, "amplitude_received"), 2u);
  EXPECT_EQ(test::count_of(d.readers, "amplitude.paired"), 2u);
  EXPECT_EQ(test::count_of(d.readers, "amplitude.missing"), 2u);
  EXPECT_EQ(test::count_of(d.rejected, "amplitude_size_mismatch"), 1u);
  EXPECT_EQ(test::count_of(d.dropped, "superseded"), 0u);
}

// A dataset with an amplitude column in every frame: a pane and its speckle, the amplitude 1000 + i.
constexpr int kReplayFrames = 6;

io::Dataset amplitude_dataset(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  io::DatasetInfo info;
  info.width = 640;
  info.height = 480;
  info.intrinsics = test::vga_intrinsics();
  io::DatasetWriter writer(dir.string(), info);
  for (int i = 0; i < kReplayFrames; ++i) {
    writer.add_frame(i, i * test::kFramePeriodNs, test::pane_frame_mm(), cv::Mat(), cv::Mat(),
                     cv::Mat(480, 640, CV_16UC1, cv::Scalar(1000 + i)));
  }
  writer.close();
  return io::Dataset::open(dir.string());
}

// Replays the dataset into a node (on the ROS 2 wire when `ros2`) and returns the node's counters
// once every frame is accounted for (bounded).
DiagnosticsSnapshot replay_into_node(const io::Dataset& dataset, int domain, bool ros2) {
  dds::Participant sensors(test::loopback_options(domain)), onboard(test::loopback_options(domain));
  GlassFusionOptions options;
  options.participant = &onboard;
  if (ros2) options.ros2 = ros::Ros2Topics{};
  GlassFusionComponent node(options);
  dds_tools::ReplayOptions replay;
  if (ros2) replay.ros2 = ros::Ros2Topics{};
  replay.rate_hz = 20;
  const auto sent = dds_tools::replay_dataset(sensors, dataset, replay);
  EXPECT_EQ(sent.frames, static_cast<uint64_t>(kReplayFrames));
  const auto until = std::chrono::steady_clock::now() + 5s;
  DiagnosticsSnapshot d;
  do {
    std::this_thread::sleep_for(20ms);
    d = node.diagnostics();
  } while (d.frames_out + test::count_of(d.dropped, "superseded") < kReplayFrames && std::chrono::steady_clock::now() < until);
  // The replay starts once its writer has matched; the node's best-effort reader can take a moment
  // longer to match it, and what is sent before is not delivered (1 run in 6 here lost the first 2).
  EXPECT_GE(d.frames_in, static_cast<uint64_t>(kReplayFrames - 2));
  EXPECT_TRUE(d.rejected.empty());
  return d;
}

// replay carries the amplitude column in the DepthFrame's amplitude plane, and the node hands it to
// the pipeline with every frame it processes.
TEST(ReplayAmplitude, NativeReplaySendsEachFramesAmplitudeInItsDepthFrame) {
  const DiagnosticsSnapshot d = replay_into_node(amplitude_dataset("glassfuse_native_amplitude"), 229, false);
  EXPECT_EQ(test::count_of(d.conditions, "amplitude_received"), d.frames_out);
  EXPECT_GE(d.frames_out, static_cast<uint64_t>(kReplayFrames - 2));
}

// replay --ros2 publishes it on the amplitude topic, and the node pairs it with its depth image.
TEST(Ros2Wire, ReplayOfADatasetWithAmplitudePublishesItAndTheNodePairsEveryFrame) {
  const DiagnosticsSnapshot d = replay_into_node(amplitude_dataset("glassfuse_ros2_amplitude"), 227, true);
  // The replay waits for the depth and CameraInfo readers only: the amplitude topic's discovery
  // may finish a frame later, and that first frame then goes on without its amplitude.
  const uint64_t paired = test::count_of(d.readers, "amplitude.paired");
  EXPECT_GE(paired + 1, d.frames_in);
  EXPECT_GE(paired, static_cast<uint64_t>(kReplayFrames - 3));
  EXPECT_LE(test::count_of(d.readers, "amplitude.missing"), d.frames_in - paired);
  // Every processed frame that was paired reached the pipeline with its amplitude.
  const auto received = static_cast<int64_t>(test::count_of(d.conditions, "amplitude_received"));
  EXPECT_LE(received, static_cast<int64_t>(paired));
  EXPECT_GE(received, static_cast<int64_t>(paired) - static_cast<int64_t>(test::count_of(d.dropped, "superseded")));
}

}  // namespace
}  // namespace glassfuse
