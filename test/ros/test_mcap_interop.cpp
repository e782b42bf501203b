// Our MCAP files read by an independent reader, and an independent writer's files read by us: the
// npm packages Foxglove uses (@mcap/core, @foxglove/rosmsg2-serialization), run by node through
// tools/mcap-check/mcap-check.mjs (installed by scripts/install-deps).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/map_file.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"
#include "glassfuse/pipeline_parameters.hpp"
#include "glassfuse/ros/bag_import.hpp"
#include "glassfuse/ros/dataset_export.hpp"
#include "glassfuse/sim/simulator.hpp"
#include "glassfuse/tools/offline.hpp"
#include "ros_test_data.hpp"

namespace glassfuse::ros {
namespace {

namespace fs = std::filesystem;

bool has(const std::string& line, const std::string& part) { return line.find(part) != std::string::npos; }

// The byte sum of a message's pixels, as mcap-check prints it: {"bytes":N,"sum":S,...}.
std::string data_field(const cv::Mat& image) {
  const size_t bytes = image.total() * image.elemSize();
  uint64_t sum = 0;
  const cv::Mat continuous = image.isContinuous() ? image : image.clone();
  for (size_t i = 0; i < bytes; ++i) sum += continuous.data[i];
  return "\"data\":{\"bytes\":" + std::to_string(bytes) + ",\"sum\":" + std::to_string(sum) + ",";
}

// The number after `key` (a JSON field such as "\"x\":") at or after `from` in `line`; NaN if absent.
double interop_number(const std::string& line, const std::string& key, size_t from = 0) {
  const size_t at = line.find(key, from);
  return at == std::string::npos ? std::nan("") : std::strtod(line.c_str() + at + key.size(), nullptr);
}

size_t interop_count(const std::string& line, const std::string& part) {
  size_t n = 0;
  for (size_t at = line.find(part); at != std::string::npos; at = line.find(part, at + 1)) ++n;
  return n;
}

TEST(McapInterop, AnIndependentReaderDecodesEveryMessageWeExport) {
  const auto dir = test::scratch_dir("interop_export");
  sim::Scenario scenario = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/head_on_clear.yaml");
  scenario.frames = 8;
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
  const io::Dataset dataset = io::Dataset::open(dir / "dataset");
  tools::process_dataset(dataset, (dir / "result").string(), make_preset("preset1"));
  const std::string mcap = (dir / "flight.mcap").string();
  const ExportSummary e = export_dataset_mcap((dir / "dataset").string(), (dir / "result").string(), mcap, McapCompression::zstd);
  ASSERT_TRUE(fs::exists(dir / "result" / "map.yaml"));  // poses and the map on: process saved its map
  const io::MapFile map = io::read_map_file((dir / "result" / "map.yaml").string());
  ASSERT_FALSE(map.panes.empty());
  ASSERT_FALSE(dataset.poses().empty());

  std::string out;
  REQUIRE_MCAP_CHECK("read '" + mcap + "'", out);
  const auto rows = test::lines(out);
  ASSERT_FALSE(rows.empty());
  // The summary and index are what the reader seeked through.
  EXPECT_TRUE(has(rows[0], "\"messages\":\"" + std::to_string(e.messages) + "\"")) << rows[0];
  // depth, camera info, range, sonar cone, fused, mask, detections, /tf, pane map; none without messages.
  EXPECT_TRUE(has(rows[0], "\"channels\":9")) << rows[0];
  EXPECT_TRUE(has(rows[0], "\"empty_channels\":[]")) << rows[0];
  ASSERT_EQ(rows.size(), e.messages + 1);

  const auto results = io::read_result((dir / "result").string());
  const Ros2Topics topics;
  const scene::SceneNames names;
  size_t depth = 0, info = 0, range = 0, fused = 0, mask = 0, detections = 0, transforms = 0, pane_maps = 0, cones = 0;
  int total_detections = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const std::string& r = rows[i];
    if (has(r, "\"topic\":\"" + topics.depth + "\"")) {
      const cv::Mat mm = dataset.load_depth(depth);
      EXPECT_TRUE(has(r, "\"encoding\":\"16UC1\"") && has(r, "\"width\":640") && has(r, "\"step\":1280")) << r.substr(0, 300);
      EXPECT_TRUE(has(r, data_field(mm))) << "depth " << depth;
      EXPECT_TRUE(has(r, "\"log_time\":\"" + std::to_string(dataset.frames()[depth].stamp_ns) + "\""));
      ++depth;
    } else if (has(r, "\"topic\":\"" + topics.camera_info + "\"")) {
      const auto& k = dataset.info().intrinsics;
      std::ostringstream want;
      want.precision(10);  // dataset.yaml's precision; JSON prints the shortest exact form
      want << "\"k\":[" << k.fx << ",0," << k.cx << ",0," << k.fy << "," << k.cy << ",0,0,1]";
      EXPECT_TRUE(has(r, want.str())) << r << " wanted " << want.str();
      ++info;
    } else if (has(r, "\"topic\":\"" + topics.range + "\"")) {
      EXPECT_TRUE(has(r, "\"schema\":\"sensor_msgs/msg/Range\"")) << r;
      ++range;
    } else if (has(r, "\"topic\":\"" + topics.fused + "\"")) {
      const cv::Mat fused_mm = cv::imread((dir / "result" / results[fused].fused).string(), cv::IMREAD_UNCHANGED);
      EXPECT_TRUE(has(r, data_field(fused_mm))) << "fused " << fused;
      ++fused;
    } else if (has(r, "\"topic\":\"" + topics.mask + "\"")) {
      const cv::Mat m = cv::imread((dir / "result" / results[mask].mask).string(), cv::IMREAD_UNCHANGED);
      EXPECT_TRUE(has(r, "\"encoding\":\"mono8\"") && has(r, data_field(m))) << "mask " << mask;
      ++mask;
    } else if (has(r, "\"topic\":\"" + topics.detections + "\"")) {
      EXPECT_TRUE(has(r, "\"schema\":\"glassfuse_msgs/msg/GlassDetections\"")) << r.substr(0, 200);
      EXPECT_EQ(interop_number(r, "\"processing_us\":"), results[detections].processing_us) << r.substr(0, 300);
      // As many as frames.csv counts (the mask's largest regions), with their pixels all glass pixels of the mask.
      const cv::Mat m = cv::imread((dir / "result" / results[detections].mask).string(), cv::IMREAD_UNCHANGED);
      EXPECT_EQ(interop_count(r, "\"filled_pixels\":"), static_cast<size_t>(results[detections].detections)) << r.substr(0, 300);
      double filled = 0;
      for (size_t at = r.find("\"filled_pixels\":"); at != std::string::npos; at = r.find("\"filled_pixels\":", at + 1)) {
        filled += interop_number(r, "\"filled_pixels\":", at);
      }
      EXPECT_LE(filled, cv::countNonZero(m)) << "detections " << detections;
      if (results[detections].detections > 0) {
        EXPECT_GT(filled, 0.5 * cv::countNonZero(m)) << "detections " << detections;
      }
      total_detections += results[detections].detections;
      ++detections;
    } else if (has(r, "\"topic\":\"" + names.sonar_cone + "\"")) {
      EXPECT_TRUE(has(r, "\"type\":11") && has(r, "\"frame_id\":\"tof\"")) << r.substr(0, 300);
      ++cones;
    } else if (has(r, "\"topic\":\"/tf\"")) {
      // poses.csv, row for row: the camera centre and its orientation (camera -> world).
      ASSERT_LT(transforms, dataset.poses().size());
      const CameraPose& p = dataset.poses()[transforms];
      EXPECT_TRUE(has(r, "\"frame_id\":\"world\"},\"child_frame_id\":\"tof\"")) << r;
      EXPECT_TRUE(has(r, "\"log_time\":\"" + std::to_string(p.stamp_ns) + "\"")) << r;
      const size_t t = r.find("\"translation\"");
      EXPECT_DOUBLE_EQ(interop_number(r, "\"x\":", t), p.position.x()) << r;
      EXPECT_DOUBLE_EQ(interop_number(r, "\"y\":", t), p.position.y()) << r;
      EXPECT_DOUBLE_EQ(interop_number(r, "\"z\":", t), p.position.z()) << r;
      const size_t q = r.find("\"rotation\"");
      EXPECT_NEAR(interop_number(r, "\"x\":", q), p.orientation.x(), 1e-12) << r;
      EXPECT_NEAR(interop_number(r, "\"w\":", q), p.orientation.w(), 1e-12) << r;
      ++transforms;
    } else if (has(r, "\"topic\":\"" + names.pane_map + "\"")) {
      // DELETEALL, then a polygon and a label per pane of map.yaml, by id.
      EXPECT_EQ(interop_count(r, "\"action\":3"), 1u) << r.substr(0, 300);
      EXPECT_EQ(interop_count(r, "\"type\":11,\"action\":0"), map.panes.size()) << r.substr(0, 300);
      EXPECT_EQ(interop_count(r, "\"type\":9,\"action\":0"), map.panes.size());
      for (const io::MapFilePane& pane : map.panes) {
        EXPECT_TRUE(has(r, "\"text\":\"pane " + std::to_string(pane.id) + "\\n" + std::to_string(pane.observations) + " obs"))
            << "pane " << pane.id;
        EXPECT_TRUE(has(r, "\"ns\":\"panes\",\"id\":" + std::to_string(pane.id) + ",\"type\":11")) << "pane " << pane.id;
      }
      ++pane_maps;
    } else {
      ADD_FAILURE() << "unexpected message " << r.substr(0, 200);
    }
  }
  EXPECT_EQ(depth, 8u);
  EXPECT_EQ(info, 8u);
  EXPECT_EQ(range, dataset.sonar().size());
  EXPECT_EQ(fused, 8u);
  EXPECT_EQ(mask, 8u);
  EXPECT_EQ(detections, 8u);
  EXPECT_GT(total_detections, 0) << "the flight should show its pane";
  EXPECT_EQ(e.detections, static_cast<size_t>(total_detections));
  EXPECT_EQ(transforms, dataset.poses().size());
  EXPECT_EQ(e.poses, dataset.poses().size());
  EXPECT_EQ(pane_maps, 1u);
  EXPECT_EQ(cones, dataset.sonar().size());
  EXPECT_EQ(e.panes, map.panes.size());

  // docs/foxglove/layout.json opens this file: every topic its panels read is here with the type the
  // panel draws, except the occupancy markers (an export carries no occupancy map).
  std::string layout;
  REQUIRE_MCAP_CHECK("layout '" + std::string(GLASSFUSE_SOURCE_DIR) + "/docs/foxglove/layout.json' '" + mcap + "'", layout);
  EXPECT_TRUE(has(layout, "\"missing\":[\"/glassfuse/occupancy\"]")) << layout;
  for (const char* shown : {"{\"topic\":\"/glassfuse/pane_map\",\"panel\":\"3D!glassfuse\",\"schema\":\"visualization_msgs/msg/MarkerArray\"}",
                            "{\"topic\":\"/tf\",\"panel\":\"3D!glassfuse\",\"schema\":\"tf2_msgs/msg/TFMessage\"}",
                            "{\"topic\":\"/glassfuse/fused_depth\",\"panel\":\"Image!depth\",\"schema\":\"sensor_msgs/msg/Image\"}",
                            "{\"topic\":\"/glassfuse/glass_mask\",\"panel\":\"Image!mask\",\"schema\":\"sensor_msgs/msg/Image\"}",
                            "\"schema\":\"glassfuse_msgs/msg/GlassDetections\""}) {
    EXPECT_TRUE(has(layout, shown)) << shown << " in " << layout;
  }
}

// A dataset without sonar and poses, exported without a result: the channels of what it has and no
// others (an empty /sonar/range was declared before).
TEST(McapInterop, ExportDeclaresNoChannelWithoutMessages) {
  const auto dir = test::scratch_dir("interop_export_bare");
  sim::Scenario scenario = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/head_on_clear.yaml");
  scenario.frames = 3;
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
  std::ofstream((dir / "dataset" / "sonar.csv").string()) << "stamp_ns,range_m\n";
  fs::remove(dir / "dataset" / "poses.csv");
  const std::string mcap = (dir / "bare.mcap").string();
  const ExportSummary e = export_dataset_mcap((dir / "dataset").string(), "", mcap, McapCompression::none);
  EXPECT_EQ(e.sonar, 0u);
  EXPECT_EQ(e.poses, 0u);
  std::string out;
  REQUIRE_MCAP_CHECK("read '" + mcap + "'", out);
  const auto rows = test::lines(out);
  ASSERT_FALSE(rows.empty());
  EXPECT_TRUE(has(rows[0], "\"channels\":2")) << rows[0];  // depth and camera info
  EXPECT_TRUE(has(rows[0], "\"empty_channels\":[]")) << rows[0];
  EXPECT_FALSE(has(out, "/sonar/range"));
  EXPECT_FALSE(has(out, "\"topic\":\"/tf\""));
}

// An occupancy map (a wall 2 m ahead), written as a .bt file, read back as `export --occupancy` does and
// exported: the Octomap carries the octree's bytes, the CUBE_LIST one cube per occupied cell.
TEST(McapInterop, ExportWritesTheOccupancyMapAsOctomapAndVoxels) {
  const auto dir = test::scratch_dir("interop_export_occupancy");
  sim::Scenario scenario = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/head_on_clear.yaml");
  scenario.frames = 2;
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
  occupancy::OccupancyMap map;
  map.integrate(cv::Mat(120, 160, CV_32FC1, cv::Scalar(2.0f)), cv::Mat(), CameraIntrinsics{150, 150, 79.5, 59.5}, CameraPose{});
  ASSERT_GT(map.occupied_count(), 100u);
  { std::ofstream((dir / "fused.bt").string(), std::ios::binary) << map.bt_file(); }
  const occupancy::BtFile bt = occupancy::read_bt_file((dir / "fused.bt").string());
  EXPECT_EQ(bt.binary_data, map.binary_data());
  EXPECT_DOUBLE_EQ(bt.resolution, 0.05);
  ExportOccupancy o;
  o.binary_data = bt.binary_data;
  o.resolution = bt.resolution;
  for (const auto& c : occupancy::occupied_cells_of_binary(bt.binary_data, bt.resolution)) o.voxels.push_back({{c.x, c.y, c.z}, false});
  EXPECT_EQ(o.voxels.size(), map.occupied_count());
  const std::string mcap = (dir / "occupancy.mcap").string();
  const ExportSummary e = export_dataset_mcap((dir / "dataset").string(), "", mcap, McapCompression::zstd, {}, {}, false, &o);
  EXPECT_EQ(e.voxels, map.occupied_count());
  std::string out;
  REQUIRE_MCAP_CHECK("read '" + mcap + "'", out);
  EXPECT_TRUE(has(out, "\"empty_channels\":[]")) << out.substr(0, 300);
  size_t octomaps = 0, markers = 0;
  for (const auto& r : test::lines(out)) {
    if (has(r, "\"topic\":\"/glassfuse/octomap\"")) {
      EXPECT_TRUE(has(r, "\"binary\":true,\"id\":\"OcTree\",\"resolution\":0.05"));
      // int8[] decodes as an array of numbers: as many as the octree's bytes.
      const size_t data = r.find("\"data\":[");
      ASSERT_NE(data, std::string::npos);
      EXPECT_EQ(interop_count(r.substr(data, r.find(']', data) - data), ",") + 1, bt.binary_data.size());
      ++octomaps;
    } else if (has(r, "\"topic\":\"/glassfuse/occupancy\"")) {
      EXPECT_TRUE(has(r, "\"type\":6") && has(r, "\"scale\":{\"x\":0.05,\"y\":0.05,\"z\":0.05}"));
      const size_t points = r.rfind("\"points\":[");  // the CUBE_LIST, after the DELETEALL
      EXPECT_EQ(interop_count(r.substr(points, r.find(']', points) - points), "{\"x\":"), map.occupied_count());
      ++markers;
    }
  }
  EXPECT_EQ(octomaps, 1u);
  EXPECT_EQ(markers, 1u);
  // Two bytes are a root whose eight children are occupied leaves (OctoMap: bit 2i+1 set, 2i clear): 8 x 2^45 cells,
  // refused before listing; a byte left over is not one octree.
  try {
    const auto listed = occupancy::occupied_cells_of_binary(std::string("\xAA\xAA", 2), 0.05);
    ADD_FAILURE() << "a root of occupied leaves was listed: " << listed.size() << " cells";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(has(error.what(), "over the cap of 1000000")) << error.what();
  }
  EXPECT_THROW(occupancy::occupied_cells_of_binary(std::string("\x01\x02\x03", 3), 0.05), std::invalid_argument);
  // Not a .bt file: refused naming it (before export makes anything).
  { std::ofstream((dir / "not.bt").string()) << "hello\n"; }
  EXPECT_THROW(occupancy::read_bt_file((dir / "not.bt").string()), std::runtime_error);
}

class IndependentWriter : public ::testing::TestWithParam<const char*> {};

TEST_P(IndependentWriter, ItsMcapImportsPixelForPixel) {
  const auto dir = test::scratch_dir(std::string("interop_writer_") + GetParam());
  const std::string mcap = (dir / "theirs.mcap").string();
  std::string out;
  REQUIRE_MCAP_CHECK("write '" + mcap + "' " + GetParam() + " 5 64 48", out);
  ImportOptions o;
  o.bag = mcap;
  o.out = (dir / "dataset").string();
  o.depth_topic = "/camera/depth";
  o.camera_info_topic = "/camera/info";
  o.range_topic = "/sonar";
  o.pose_topic = "/pose";
  const ImportSummary s = import_bag(o);
  EXPECT_EQ(s.frames, 5u);
  EXPECT_EQ(s.sonar, 10u);
  EXPECT_EQ(s.sonar_no_echo, 5u);  // the +inf readings
  EXPECT_EQ(s.poses, 5u);
  const io::Dataset d = io::Dataset::open(o.out);
  EXPECT_DOUBLE_EQ(d.info().intrinsics.fx, 500.0);
  EXPECT_DOUBLE_EQ(d.info().intrinsics.fy, 501.0);
  EXPECT_DOUBLE_EQ(d.info().intrinsics.cx, 32.0);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(d.frames()[i].stamp_ns, 1700000000000000000LL + i * 100000000LL);  // header stamps, not log times
    const cv::Mat mm = d.load_depth(i);
    int wrong = 0;
    for (int y = 0; y < 48; ++y) {
      for (int x = 0; x < 64; ++x) wrong += mm.at<uint16_t>(y, x) != (7 * x + 13 * y + 101 * i) % 5000;
    }
    EXPECT_EQ(wrong, 0) << "frame " << i;
  }
  ASSERT_EQ(d.sonar().size(), 10u);
  EXPECT_NEAR(d.sonar()[2].range_m, 1.51, 1e-6);
  EXPECT_NEAR(d.sonar()[3].range_m, 6.45, 1e-6);  // +inf = no echo = max_range
  std::ifstream poses(fs::path(o.out) / "poses.csv");
  std::string header, row;
  std::getline(poses, header);
  EXPECT_EQ(header, "stamp_ns,x,y,z,qx,qy,qz,qw");
  for (int i = 0; i < 4; ++i) std::getline(poses, row);
  EXPECT_EQ(row, "1700000000300000000,3,6,0.5,0,0,0,1");
}

INSTANTIATE_TEST_SUITE_P(Compressions, IndependentWriter, ::testing::Values("none", "zstd"));

}  // namespace
}  // namespace glassfuse::ros
