// The ROS 2 wire against another DDS implementation, as a ROS 2 system on rmw_cyclonedds_cpp sees
// it: `glassfuse node --ros2 --localhost` (Fast DDS) in one process, tools/cyclone-ros2-check (Cyclone
// DDS, rosidl's DDS types compiled by idlc, no glassfuse code) in another, UDP over 127.0.0.1 only.
// The Cyclone side publishes a glass pane as a ROS 2 ToF driver and sonar would and checks what the
// node answers on its three output topics (docs/ros2-cyclone.md).
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "support/child_process.hpp"

namespace glassfuse::test {
namespace {

using namespace std::chrono_literals;

// key=value pairs of the check's RESULT line.
std::map<std::string, std::string> result_of(const std::string& output) {
  std::map<std::string, std::string> fields;
  const size_t line = output.rfind("RESULT ");
  if (line == std::string::npos) return fields;
  std::istringstream words(output.substr(line + 7, output.find('\n', line) - line - 7));
  std::string word;
  while (words >> word) {
    const size_t eq = word.find('=');
    if (eq != std::string::npos) fields[word.substr(0, eq)] = word.substr(eq + 1);
  }
  return fields;
}

long long number(const std::map<std::string, std::string>& fields, const std::string& key) {
  const auto found = fields.find(key);
  return found == fields.end() ? -1 : std::stoll(found->second);
}

TEST(Ros2Cyclone, ACycloneDdsDriverAndViewerGetEveryFrameBackWithItsStampAndThePaneFound) {
  constexpr int kDomain = 196;  // this test's own
  constexpr int kFrames = 20;
  const std::string dir = ::testing::TempDir();
  ChildProcess node({GLASSFUSE_CLI, "node", "--ros2", "--localhost", "--domain", std::to_string(kDomain), "--duration",
                     "60", "--quiet"},
                    dir + "glassfuse_node_cyclone.log");
  ASSERT_TRUE(node.started());
  // The node's participant first: both sides then take their well-known ports in a known order.
  ASSERT_TRUE(node.wait_for_output("on domain", 20s)) << node.output();

  ChildProcess check({CYCLONE_ROS2_CHECK, "--domain", std::to_string(kDomain), "--frames", std::to_string(kFrames),
                      "--rate", "10", "--lockstep", "--frame-timeout", "5", "--match-timeout", "15"},
                     dir + "cyclone_ros2_check.log");
  ASSERT_TRUE(check.started());
  // Lockstep: the next frame once the last one is back, so a loaded machine (a busy node replaces a
  // waiting frame by the newest) cannot lose a frame. The check's default --sync-wait 3.5 s after
  // frame 0 lets the node's writers' heartbeat reach Cyclone, which would otherwise skip the second
  // fused depth and mask (docs/ros2-cyclone.md). ~7 s in all.
  const int check_status = check.wait_exit(60s);
  const std::string report = check.output();
  EXPECT_EQ(check_status, 0) << report << "\nnode:\n" << node.output();
  const auto r = result_of(report);
  ASSERT_FALSE(r.empty()) << "no RESULT line:\n" << report;

  // Every frame came back on all three topics, stamped as sent, and nothing else came.
  EXPECT_EQ(number(r, "sent"), kFrames);
  EXPECT_EQ(number(r, "fused"), kFrames) << report;
  EXPECT_EQ(number(r, "mask"), kFrames) << report;
  EXPECT_EQ(number(r, "detections"), kFrames) << report;
  EXPECT_EQ(number(r, "complete"), kFrames) << report;
  EXPECT_EQ(number(r, "unknown_stamps"), 0) << report;
  EXPECT_EQ(number(r, "duplicates"), 0) << report;
  EXPECT_EQ(number(r, "bad_format"), 0) << report;  // encodings, sizes, steps, frame ids
  // The node numbers the frames it receives from 0: seq = the frame's index, no gap.
  EXPECT_EQ(number(r, "seq_offset"), 0) << report;
  EXPECT_EQ(number(r, "seq_breaks"), 0) << report;
  // From the second frame (a confirmed speckle) the pane is found at the sonar's 2 m, the mask covers
  // at least 90 % of its 240 x 200 pixels and nothing outside, the fill is at the pane's depth.
  EXPECT_EQ(number(r, "glass_expected"), kFrames - 1);
  EXPECT_EQ(number(r, "glass_found"), kFrames - 1) << report;
  EXPECT_GE(number(r, "min_mask_in_pane"), 240 * 200 * 9 / 10) << report;
  EXPECT_EQ(number(r, "max_mask_outside"), 0) << report;
  EXPECT_EQ(number(r, "max_filled_off_depth"), 0) << report;

  // The node took every frame (no rejected CameraInfo or image) and published each once.
  EXPECT_EQ(node.stop(10s), 0) << node.output();
  const std::string summary = node.output();
  EXPECT_NE(summary.find("stopped: in 20 out 20 dropped [-] rejected [-]"), std::string::npos) << summary;
}

// `glassfuse mapper --ros2` against Cyclone DDS reading rosidl's octomap_msgs/Octomap, as rviz2's
// octomap plugin on rmw_cyclonedds_cpp would: the type's name and layout agree (the map of the start,
// which the mapper publishes before any frame: no FusedDepth can come from the Cyclone side, so its
// data is the empty tree's; test_mapper checks a flight's octree, bytes and all, on Fast DDS).
TEST(Ros2Cyclone, ACycloneDdsViewerReadsTheMappersOctomap) {
  constexpr int kDomain = 198;  // this test's own (197 is the manual run of docs/ros2-cyclone.md)
  const std::string dir = ::testing::TempDir();
  ChildProcess mapper({GLASSFUSE_CLI, "mapper", "--ros2", "--localhost", "--domain", std::to_string(kDomain),
                       "--duration", "60", "--quiet", "--set", "mapper.frame_id=map"},
                      dir + "glassfuse_mapper_cyclone.log");
  ASSERT_TRUE(mapper.started());
  ASSERT_TRUE(mapper.wait_for_output("on domain", 20s)) << mapper.output();
  ChildProcess check({CYCLONE_OCTOMAP_CHECK, "--domain", std::to_string(kDomain), "--match-timeout", "15", "--timeout", "15"},
                     dir + "cyclone_octomap_check.log");
  ASSERT_TRUE(check.started());
  const int status = check.wait_exit(60s);
  const std::string report = check.output();
  ASSERT_EQ(status, 0) << report << "\nmapper:\n" << mapper.output();
  const auto r = result_of(report);
  EXPECT_EQ(number(r, "binary"), 1) << report;
  EXPECT_EQ(r.count("id") ? r.at("id") : "", "OcTree") << report;
  EXPECT_EQ(number(r, "resolution_um"), 50000) << report;  // mapper.resolution_m 0.05
  EXPECT_EQ(r.count("frame_id") ? r.at("frame_id") : "", "map") << report;  // mapper.frame_id, set above
  EXPECT_EQ(number(r, "data_bytes"), 0) << report;          // the empty tree
}

}  // namespace
}  // namespace glassfuse::test
