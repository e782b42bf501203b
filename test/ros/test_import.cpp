// `glassfuse import` as a library: real bags, round trips through MCAP, and every bad-bag refusal
// with the message a user sees. A failed import leaves nothing behind.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/pipeline_parameters.hpp"
#include "glassfuse/ros/bag_import.hpp"
#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/ros/dataset_export.hpp"
#include "glassfuse/ros/mcap_writer.hpp"
#include "glassfuse/sim/simulator.hpp"
#include "glassfuse/tools/offline.hpp"
#include "import_test_support.hpp"
#include "ros_test_data.hpp"

namespace glassfuse::ros {
namespace {

namespace fs = std::filesystem;
using test::ros_data;

using test::kSpotDepth;
using test::spot_options;
using test::expect_refused;

TEST(Import, SpotRos1BagBecomesAOneFrameDataset) {
  const auto dir = test::scratch_dir("spot");
  const ImportSummary s = import_bag(spot_options(dir));
  EXPECT_EQ(s.frames, 1u);
  EXPECT_EQ(s.width, 424);
  EXPECT_EQ(s.height, 240);
  EXPECT_EQ(s.depth_encoding, "16UC1");
  ASSERT_EQ(s.ignored.size(), 3u);  // the mono8 and rgb8 camera topics
  const io::Dataset d = io::Dataset::open(dir / "dataset");
  ASSERT_EQ(d.frames().size(), 1u);
  EXPECT_DOUBLE_EQ(d.info().intrinsics.fx, 212.0);
  const cv::Mat depth = d.load_depth(0);
  EXPECT_EQ(cv::countNonZero(depth), 65429);
  EXPECT_EQ(d.frames()[0].stamp_ns, s.first_stamp_ns);
  EXPECT_GT(s.first_stamp_ns, 1600000000LL * 1000000000LL);  // the header's stamp, not 0
  // A bag has no ground truth: no empty gt/ and gt_depth/ folders that read as "truth missing".
  EXPECT_TRUE(std::filesystem::is_directory(dir / "dataset" / "depth"));
  EXPECT_FALSE(std::filesystem::exists(dir / "dataset" / "gt"));
  EXPECT_FALSE(std::filesystem::exists(dir / "dataset" / "gt_depth"));
}

// The Spot bag's messages arrive at 0, 0.196, 1.222 and 1.408 s (python3 rosbag read_messages),
// the depth frame first.
TEST(Import, AWindowOfTheBagSkipsAndCountsWhatLiesOutside) {
  auto dir = test::scratch_dir("spot_window");
  ImportOptions o = spot_options(dir);
  o.end_s = 0.5;
  o.out += "/";  // as a shell completes a folder name: the folder, not a child of it
  const ImportSummary s = import_bag(o);
  EXPECT_EQ(s.frames, 1u);
  EXPECT_EQ(s.outside_window, 2u);
  EXPECT_NE(describe(s).find("window: 2 messages"), std::string::npos) << describe(s);
  EXPECT_TRUE(fs::is_regular_file(dir / "dataset" / "dataset.yaml"));
  dir = test::scratch_dir("spot_window_late");
  o = spot_options(dir);
  o.start_s = 0.1;  // after the only depth frame
  expect_refused(o, "no message on /spot/depth/frontleft/image");
}

TEST(Import, CompressedDepthBagGivesTheSameDepthAsTheRawBag) {
  const auto dir = test::scratch_dir("spot_compressed");
  ImportOptions raw = spot_options(dir);
  import_bag(raw);
  ImportOptions packed = raw;
  packed.bag = ros_data("spot_compressed_depth.bag");
  packed.depth_topic = std::string(kSpotDepth) + "/compressedDepth";
  packed.out = (dir / "packed").string();
  import_bag(packed);
  const cv::Mat a = io::Dataset::open(raw.out).load_depth(0);
  const cv::Mat b = io::Dataset::open(packed.out).load_depth(0);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
}

TEST(ImportRefuses, ATopicThatIsNotInTheBagAndListsThoseThatAre) {
  const auto dir = test::scratch_dir("missing_topic");
  ImportOptions o = spot_options(dir);
  o.depth_topic = "/tof/depth/image_raw";
  expect_refused(o, "topic '/tof/depth/image_raw' (--depth) is not in the bag; it has:");
  expect_refused(o, "\n  /spot/depth/frontleft/image (sensor_msgs/msg/Image)");
}

TEST(ImportRefuses, AWrongTypeOnATopic) {
  const auto dir = test::scratch_dir("wrong_type");
  ImportOptions o;
  o.bag = ros_data("webots_range_0.db3");
  o.out = (dir / "dataset").string();
  o.depth_topic = "/tof";
  o.intrinsics = CameraIntrinsics{1, 1, 0, 0};
  expect_refused(o, "topic '/tof' (--depth) is sensor_msgs/msg/Range, expected sensor_msgs/msg/Image or sensor_msgs/msg/CompressedImage");
  ImportOptions r = spot_options(dir);
  r.range_topic = kSpotDepth;
  expect_refused(r, "(--range) is sensor_msgs/msg/Image, expected sensor_msgs/msg/Range");
}

TEST(ImportRefuses, AnImageEncodingThatIsNotDepth) {
  const auto dir = test::scratch_dir("encoding");
  ImportOptions o = spot_options(dir);
  o.depth_topic = "/spot/camera/hand_color/image";
  expect_refused(o, "/spot/camera/hand_color/image message #0 (sensor_msgs/msg/Image): encoding '");
  expect_refused(o, "' is not a depth encoding (16UC1, mono16, 32FC1)");
}

TEST(ImportRefuses, ATruncatedRos1Bag) {
  const auto dir = test::scratch_dir("truncated_ros1");
  ImportOptions o = spot_options(dir);
  o.bag = (dir / "cut.bag").string();
  test::write_truncated(ros_data("spot_depth_raw.bag"), o.bag, 700000);  // inside the one chunk
  expect_refused(o, "truncated or corrupt record at byte ");
  expect_refused(o, "; the part before it has no topic '/spot/depth/frontleft/image' (--depth), only: (none)");
}

TEST(ImportRefuses, AHeaderStampOfZeroUnlessBagTimeIsAsked) {
  const auto dir = test::scratch_dir("zero_stamp");
  const std::string file = (dir / "zero.mcap").string();
  {
    McapWriter w(file, McapCompression::none);
    const uint16_t depth = w.add_ros2_channel("/d", "sensor_msgs/msg/Image");
    for (int i = 0; i < 3; ++i) {
      const cv::Mat mm(4, 6, CV_16UC1, cv::Scalar(1000 + i));
      w.write(depth, 5000000000ULL + i * 100000000ULL, 0, encode_cdr(image_message(mm, 0, "tof")));
    }
    w.close();
  }
  ImportOptions o;
  o.bag = file;
  o.out = (dir / "dataset").string();
  o.depth_topic = "/d";
  o.intrinsics = CameraIntrinsics{5, 5, 3, 2};
  expect_refused(o, "/d message #0 (sensor_msgs/msg/Image): header stamp is 0 (the publisher does not stamp); use --stamps bag");
  o.stamps = StampSource::bag;
  const ImportSummary s = import_bag(o);
  EXPECT_EQ(s.frames, 3u);
  const io::Dataset d = io::Dataset::open(o.out);
  EXPECT_EQ(d.frames()[2].stamp_ns, 5200000000LL);
  EXPECT_EQ(d.load_depth(2).at<uint16_t>(1, 1), 1002);
}

TEST(ImportRefuses, AMessageWhoseBytesDoNotDecode) {
  const auto dir = test::scratch_dir("corrupt_message");
  const std::string file = (dir / "corrupt.mcap").string();
  {
    McapWriter w(file, McapCompression::zstd);
    const uint16_t depth = w.add_ros2_channel("/d", "sensor_msgs/msg/Image");
    const cv::Mat mm(4, 6, CV_16UC1, cv::Scalar(1000));
    auto good = encode_cdr(image_message(mm, 7, "tof"));
    w.write(depth, 1, 1, good);
    good.resize(good.size() - 10);  // the pixel array's stated length now runs past the end
    w.write(depth, 2, 2, good);
    w.close();
  }
  ImportOptions o;
  o.bag = file;
  o.out = (dir / "dataset").string();
  o.depth_topic = "/d";
  o.intrinsics = CameraIntrinsics{5, 5, 3, 2};
  expect_refused(o, "/d message #1 (sensor_msgs/msg/Image): CDR of ");
}

TEST(ImportRefuses, AnExistingOutputFolder) {
  const auto dir = test::scratch_dir("exists");
  ImportOptions o = spot_options(dir);
  fs::create_directories(o.out);
  std::ofstream(fs::path(o.out) / "keep.txt") << "mine\n";
  EXPECT_THROW(import_bag(o), io::DatasetError);
  EXPECT_TRUE(fs::exists(fs::path(o.out) / "keep.txt"));
}

// A short simulated flight with sonar, glass and a speckle: the dataset the round trips start from.
fs::path simulated_dataset(const std::string& name, int frames) {
  const auto dir = test::scratch_dir(name);
  sim::Scenario scenario = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/head_on_clear.yaml");
  scenario.frames = frames;
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
  return dir;
}

ImportOptions exported_options(const fs::path& dir, const std::string& mcap) {
  ImportOptions o;
  o.bag = mcap;
  o.out = (dir / "imported").string();
  const Ros2Topics topics;
  o.depth_topic = topics.depth;
  o.range_topic = topics.range;
  o.camera_info_topic = topics.camera_info;
  return o;
}

void expect_same_dataset(const io::Dataset& a, const io::Dataset& b) {
  ASSERT_EQ(a.frames().size(), b.frames().size());
  EXPECT_EQ(a.info().width, b.info().width);
  EXPECT_EQ(a.info().height, b.info().height);
  EXPECT_DOUBLE_EQ(a.info().intrinsics.fx, b.info().intrinsics.fx);
  EXPECT_DOUBLE_EQ(a.info().intrinsics.cy, b.info().intrinsics.cy);
  EXPECT_NEAR(a.info().sonar_max_range, b.info().sonar_max_range, 1e-6);
  for (size_t i = 0; i < a.frames().size(); ++i) {
    EXPECT_EQ(a.frames()[i].stamp_ns, b.frames()[i].stamp_ns) << "frame " << i;
    const cv::Mat da = a.load_depth(i), db = b.load_depth(i);
    ASSERT_EQ(da.type(), CV_16UC1);
    ASSERT_EQ(db.type(), CV_16UC1);
    EXPECT_EQ(cv::countNonZero(da != db), 0) << "frame " << i;
  }
  ASSERT_EQ(a.sonar().size(), b.sonar().size());
  for (size_t i = 0; i < a.sonar().size(); ++i) {
    EXPECT_EQ(a.sonar()[i].stamp_ns, b.sonar()[i].stamp_ns);
    EXPECT_NEAR(a.sonar()[i].range_m, b.sonar()[i].range_m, 1e-6);
  }
}

class RoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(RoundTrip, DatasetToMcapAndBackIsIdenticalInDepthAndStamps) {
  const auto dir = simulated_dataset(std::string("roundtrip_") + GetParam(), 12);
  const std::string mcap = (dir / "flight.mcap").string();
  const ExportSummary e = export_dataset_mcap((dir / "dataset").string(), "", mcap, parse_mcap_compression(GetParam()));
  EXPECT_EQ(e.frames, 12u);
  EXPECT_GT(e.sonar, 12u);
  const ImportSummary s = import_bag(exported_options(dir, mcap));
  EXPECT_EQ(s.frames, 12u);
  EXPECT_EQ(s.sonar, e.sonar);
  EXPECT_EQ(s.camera_infos, 12u);
  EXPECT_TRUE(s.intrinsics_from_camera_info);
  expect_same_dataset(io::Dataset::open(dir / "dataset"), io::Dataset::open(dir / "imported"));
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip, ::testing::Values("none", "zstd", "lz4"));

TEST(RoundTripProcess, TheImportedDatasetGivesTheSameMasks) {
  const auto dir = simulated_dataset("roundtrip_masks", 30);
  const std::string mcap = (dir / "flight.mcap").string();
  export_dataset_mcap((dir / "dataset").string(), "", mcap, McapCompression::zstd);
  import_bag(exported_options(dir, mcap));
  // The MCAP export carries no poses (the ROS 1 bag test covers them): without the map on both
  // sides, the comparison is of what the import brings back.
  auto params = make_preset("preset1");
  params.map.enabled = false;
  const auto original = tools::process_dataset(io::Dataset::open(dir / "dataset"), (dir / "r1").string(), params);
  const auto imported = tools::process_dataset(io::Dataset::open(dir / "imported"), (dir / "r2").string(), params);
  EXPECT_GT(original.frames_with_detections, 0u);  // the comparison is about glass, not empty masks
  EXPECT_EQ(original.frames_with_detections, imported.frames_with_detections);
  const auto r1 = io::read_result((dir / "r1").string()), r2 = io::read_result((dir / "r2").string());
  ASSERT_EQ(r1.size(), r2.size());
  for (size_t i = 0; i < r1.size(); ++i) {
    const cv::Mat m1 = cv::imread((dir / "r1" / r1[i].mask).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat m2 = cv::imread((dir / "r2" / r2[i].mask).string(), cv::IMREAD_UNCHANGED);
    EXPECT_EQ(cv::countNonZero(m1 != m2), 0) << "frame " << i;
  }
}

TEST(ImportRefuses, ATruncatedMcapNamingTheLastMessageRead) {
  const auto dir = simulated_dataset("truncated_mcap", 12);
  const std::string mcap = (dir / "flight.mcap").string();
  export_dataset_mcap((dir / "dataset").string(), "", mcap, McapCompression::none);
  ImportOptions o = exported_options(dir, (dir / "cut.mcap").string());
  test::write_truncated(mcap, o.bag, fs::file_size(mcap) * 6 / 10);  // mid-file, inside a chunk
  expect_refused(o, "cut.mcap: truncated record at byte ");
  expect_refused(o, " (after /");
  expect_refused(o, " message #");
}

}  // namespace
}  // namespace glassfuse::ros
