// ROS 1 bags written by ROS 1's own library (Debian's python3-rosbag, run by
// tools/rosbag-write/write_bag.py), read by our ROS 1 reader: 32FC1 depth in metres with NaN for no
// return, CameraInfo, Range (+inf = no echo) and PoseStamped, as a ROS 1 driver pair records them.
// The bag is made from a simulated dataset; importing it must give that dataset back (depth to the
// millimetre, stamps, sonar, poses) and `process` on both must give the same masks.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/pipeline_parameters.hpp"
#include "glassfuse/ros/bag_import.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/offline.hpp"
#include "ros_test_data.hpp"

namespace glassfuse::ros {
namespace {

namespace fs = std::filesystem;

constexpr char kDepth[] = "/tof/depth/image_raw";
constexpr char kCameraInfo[] = "/tof/depth/camera_info";
constexpr char kRange[] = "/sonar/range";
constexpr char kPose[] = "/tof/pose";

// A simulated flight towards glass (sonar, speckle, poses) in `dir`/dataset. The sonar's range is cut to
// 2.5 m so that, the pane starting 3.2 m away, its first readings are "no echo" (max_range).
void simulate(const fs::path& dir, int frames) {
  sim::Scenario scenario = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/head_on_clear.yaml");
  scenario.frames = frames;
  scenario.sonar.max_range_m = 2.5;
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
}

// write_bag.py on `dir`/dataset -> `dir`/flight.bag. Fails the test (never skips) when Debian's
// python3-rosbag is missing: this interop check is one of the targets.
void write_bag(const fs::path& dir, const std::string& compression) {
  std::string out;
  const std::string command = std::string("'") + GLASSFUSE_SYSTEM_PYTHON + "' '" + GLASSFUSE_ROSBAG_WRITE + "' '" +
                              (dir / "dataset").string() + "' '" + (dir / "flight.bag").string() +
                              "' --compression " + compression;
  const int status = test::run_command(command, out);
  ASSERT_EQ(status, 0) << command << "\n" << out
                       << "\n(the ROS 1 interop test needs Debian's python3-rosbag and its message packages under "
                       << GLASSFUSE_SYSTEM_PYTHON << ": run scripts/install-deps)";
  EXPECT_NE(out.find(std::string(kDepth) + " "), std::string::npos) << out;
}

ImportOptions bag_options(const fs::path& dir) {
  ImportOptions o;
  o.bag = (dir / "flight.bag").string();
  o.out = (dir / "imported").string();
  o.depth_topic = kDepth;
  o.camera_info_topic = kCameraInfo;
  o.range_topic = kRange;
  o.pose_topic = kPose;
  return o;
}

size_t no_return_pixels(const io::Dataset& d) {
  size_t zeros = 0;
  for (size_t i = 0; i < d.frames().size(); ++i) zeros += d.load_depth(i).total() - cv::countNonZero(d.load_depth(i));
  return zeros;
}

// Depth to the millimetre (NaN came back as 0), equal stamps, sonar with "no echo" as max_range, poses.
void expect_same_flight(const io::Dataset& original, const io::Dataset& imported) {
  ASSERT_EQ(original.frames().size(), imported.frames().size());
  EXPECT_EQ(imported.info().width, original.info().width);
  EXPECT_EQ(imported.info().height, original.info().height);
  EXPECT_DOUBLE_EQ(imported.info().intrinsics.fx, original.info().intrinsics.fx);
  EXPECT_DOUBLE_EQ(imported.info().intrinsics.fy, original.info().intrinsics.fy);
  EXPECT_DOUBLE_EQ(imported.info().intrinsics.cx, original.info().intrinsics.cx);
  EXPECT_DOUBLE_EQ(imported.info().intrinsics.cy, original.info().intrinsics.cy);
  // Range's limits are float32 in ROS 1.
  const double max_range = original.info().sonar_max_range;
  EXPECT_NEAR(imported.info().sonar_min_range, original.info().sonar_min_range, 1e-6);
  EXPECT_NEAR(imported.info().sonar_max_range, max_range, 1e-6);
  EXPECT_NEAR(imported.info().sonar_field_of_view, original.info().sonar_field_of_view, 1e-6);
  for (size_t i = 0; i < original.frames().size(); ++i) {
    EXPECT_EQ(imported.frames()[i].stamp_ns, original.frames()[i].stamp_ns) << "frame " << i;
    const cv::Mat a = original.load_depth(i), b = imported.load_depth(i);
    ASSERT_EQ(b.type(), CV_16UC1);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(cv::countNonZero(a != b), 0) << "frame " << i << ": depth differs after 32FC1 metres -> mm";
  }
  ASSERT_EQ(imported.sonar().size(), original.sonar().size());
  for (size_t i = 0; i < original.sonar().size(); ++i) {
    const auto& o = original.sonar()[i];
    EXPECT_EQ(imported.sonar()[i].stamp_ns, o.stamp_ns) << "sonar " << i;
    // Sent as +inf (REP 117), read back as max_range: still "no echo" to the pipeline.
    const double want = o.range_m >= max_range ? imported.info().sonar_max_range : o.range_m;
    EXPECT_NEAR(imported.sonar()[i].range_m, want, 1e-6) << "sonar " << i;
  }
  // float64 fields both ways and the same printing: poses.csv comes back byte for byte.
  const auto text = [](const io::Dataset& d) {
    const auto bytes = test::file_bytes((fs::path(d.dir()) / "poses.csv").string());
    return std::string(bytes.begin(), bytes.end());
  };
  EXPECT_EQ(text(imported), text(original));
}

TEST(Rosbag1Interop, ABagFromDebiansRosbagImportsToTheSameMasks) {
  const auto dir = test::scratch_dir("rosbag1_masks");
  simulate(dir, 24);
  ASSERT_NO_FATAL_FAILURE(write_bag(dir, "none"));
  const io::Dataset original = io::Dataset::open(dir / "dataset");
  const ImportSummary s = import_bag(bag_options(dir));
  EXPECT_EQ(s.format, "ROS 1 bag");
  EXPECT_EQ(s.depth_encoding, "32FC1");
  EXPECT_EQ(s.frames, 24u);
  EXPECT_EQ(s.camera_infos, 24u);
  EXPECT_TRUE(s.intrinsics_from_camera_info);
  EXPECT_EQ(s.poses, 24u);
  EXPECT_EQ(s.sonar, original.sonar().size());
  size_t no_echo = 0;
  for (const auto& r : original.sonar()) no_echo += r.range_m >= original.info().sonar_max_range;
  EXPECT_GT(no_echo, 0u);
  EXPECT_LT(no_echo, original.sonar().size());
  EXPECT_EQ(s.sonar_no_echo, no_echo);
  EXPECT_EQ(s.sonar_skipped, 0u);
  // Every 0 of the dataset went out as NaN and is counted on the way in; nothing else was.
  const size_t zeros = no_return_pixels(original);
  EXPECT_GT(zeros, 0u);
  EXPECT_EQ(s.invalid_depth_pixels, zeros);
  EXPECT_EQ(s.out_of_range_depth_pixels, 0u);
  EXPECT_TRUE(s.ignored.empty());
  const io::Dataset imported = io::Dataset::open(dir / "imported");
  expect_same_flight(original, imported);

  const auto params = make_preset("preset3");  // sonar filter and map on: sonar and poses count
  const auto a = tools::process_dataset(original, (dir / "r_original").string(), params);
  const auto b = tools::process_dataset(imported, (dir / "r_imported").string(), params);
  EXPECT_GT(a.frames_with_detections, 0u);  // the comparison is about glass, not empty masks
  EXPECT_GT(a.sonar_used, 0u);
  EXPECT_GT(a.frames_with_pose, 0u);
  EXPECT_EQ(b.frames_with_detections, a.frames_with_detections);
  EXPECT_EQ(b.sonar_used, a.sonar_used);
  EXPECT_EQ(b.frames_with_pose, a.frames_with_pose);
  EXPECT_EQ(tools::differing_masks((dir / "r_original").string(), (dir / "r_imported").string()), 0);
  EXPECT_EQ(io::read_result((dir / "r_imported").string()).size(), 24u);
}

// rosbag's own bz2 and lz4 chunks (roslz4's frames), not only our idea of them.
class Rosbag1Compression : public ::testing::TestWithParam<const char*> {};

TEST_P(Rosbag1Compression, CompressedChunksImportToTheSameFlight) {
  const auto dir = test::scratch_dir(std::string("rosbag1_") + GetParam());
  simulate(dir, 3);
  ASSERT_NO_FATAL_FAILURE(write_bag(dir, GetParam()));
  const ImportSummary s = import_bag(bag_options(dir));
  EXPECT_EQ(s.frames, 3u);
  expect_same_flight(io::Dataset::open(dir / "dataset"), io::Dataset::open(dir / "imported"));
}

INSTANTIATE_TEST_SUITE_P(Chunks, Rosbag1Compression, ::testing::Values("bz2", "lz4"));

}  // namespace
}  // namespace glassfuse::ros
