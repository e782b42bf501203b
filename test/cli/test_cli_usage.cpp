// The `glassfuse` binary as a newcomer meets it (issue 29): --version, suggestions for a mistyped
// subcommand, option or parameter, unknown options reported before missing required ones, one
// name (--params) for a parameter file, `info` on the real recordings, `eval --figure` without a
// folder part, `echo --timeout` after a stream that ended and the node's start line.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dds_tools/small_dataset.hpp"
#include "glassfuse/io/dataset.hpp"
#include "ros/ros_test_data.hpp"
#include "support/spawn.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;

constexpr int kEchoDomain = 205, kNodeDomain = 206, kParamDomain = 209;  // this file's own (grep test/ first)

struct Outcome {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Runs the binary through the shell (from `cwd` when given), with a bounded wait (timeout(1)).
Outcome run(const std::vector<std::string>& args, const std::string& cwd = "") {
  std::string command = cwd.empty() ? "" : "cd " + quoted(cwd) + " && ";
  command += "timeout 60 " + quoted(GLASSFUSE_CLI);
  for (const auto& a : args) command += " " + quoted(a);
  Outcome o;
  o.exit_code = run_command(command, o.output);
  return o;
}

bool has(const Outcome& o, const std::string& text) { return o.output.find(text) != std::string::npos; }

class CliUsage : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("glassfuse_cli_usage_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    dataset_ = make_small_dataset(root_ / "dataset", {0, 100000000, 200000000});
  }
  fs::path root_;
  std::string dataset_;
};

TEST_F(CliUsage, VersionNamesTheBuildAndItsLibraries) {
  const Outcome o = run({"--version"});
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(has(o, "glassfuse 0.1.0 (git ")) << o.output;
  EXPECT_TRUE(has(o, "Fast DDS 2.")) << o.output;
  EXPECT_TRUE(has(o, "OpenCV 4.")) << o.output;
}

TEST_F(CliUsage, AMistypedSubcommandGetsTheNearestOne) {
  Outcome o = run({"proces", dataset_});
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_TRUE(has(o, "unknown command 'proces'; did you mean 'process'?")) << o.output;
  o = run({"param", "sett", "speckle.r_in", "12"});
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_TRUE(has(o, "glassfuse param: unknown command 'sett'; did you mean 'set'?")) << o.output;
  o = run({"frobnicate"});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_TRUE(has(o, "unknown command 'frobnicate' (glassfuse --help lists them)")) << o.output;
}

TEST_F(CliUsage, AnUnknownOptionIsReportedBeforeAMissingRequiredOne) {
  // import needs --out; the typo is what the user must hear about first.
  Outcome o = run({"import", ros_data("spot_depth_raw.bag"), "--dpeth", "/spot/depth/frontleft/image"});
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_TRUE(has(o, "glassfuse import: unknown option --dpeth; did you mean '--depth'?")) << o.output;
  EXPECT_FALSE(has(o, "required")) << o.output;
  o = run({"process", dataset_, "--outt=" + (root_ / "r").string()});
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_TRUE(has(o, "unknown option --outt; did you mean '--out'?")) << o.output;
  // Values that look like options are not options.
  EXPECT_EQ(run({"process", dataset_, "--out", (root_ / "r").string(), "--set", "sonar.offset_m=-0.05"}).exit_code == 2, false);
}

TEST_F(CliUsage, AMistypedParameterNameGetsTheNearestOne) {
  const Outcome o = run({"process", dataset_, "--out", (root_ / "r").string(), "--set", "speckle.r_inn=12"});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_TRUE(has(o, "speckle.r_inn: no such parameter; did you mean 'speckle.r_in'?")) << o.output;
  EXPECT_FALSE(fs::exists(root_ / "r"));
}

TEST_F(CliUsage, ParamsNamesTheParameterFileEverywhereAndConfigStillWorks) {
  const std::string file = std::string(GLASSFUSE_CONFIG_DIR) + "/presets/preset2.yaml";
  const Outcome with_params = run({"process", dataset_, "--out", (root_ / "a").string(), "--params", file});
  EXPECT_EQ(with_params.exit_code, 0) << with_params.output;
  const Outcome with_config = run({"process", dataset_, "--out", (root_ / "b").string(), "--config", file});
  EXPECT_EQ(with_config.exit_code, 0) << with_config.output;
  for (const char* command : {"process", "map", "calibrate-speckle", "node", "mapper"}) {
    EXPECT_TRUE(has(run({command, "--help"}), "--params")) << command;
  }
  // The file is checked under either name.
  EXPECT_NE(run({"process", dataset_, "--out", (root_ / "c").string(), "--params", (root_ / "none.yaml").string()}).exit_code, 0);
}

// mapper --ros2 (docs/mapping.md, "Failure behaviour"): a bad or colliding ROS 2 name is refused
// before anything starts, and a --ros2-* option without --ros2 by the parser.
TEST_F(CliUsage, MapperRos2RefusesBadNamesBeforeStarting) {
  Outcome o = run({"mapper", "--ros2", "--ros2-octomap", "/tof/pose", "--localhost", "--duration", "1"});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_TRUE(has(o, "the pose and octomap topics are both '/tof/pose'")) << o.output;
  EXPECT_FALSE(has(o, "mapper /glassfuse_mapper on domain")) << o.output;  // it never started
  o = run({"mapper", "--ros2", "--ros2-pose", "/tof/2pose", "--localhost", "--duration", "1"});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_TRUE(has(o, "a token starts with a digit")) << o.output;
  o = run({"mapper", "--ros2-octomap", "/map", "--localhost", "--duration", "1"});
  EXPECT_NE(o.exit_code, 0) << o.output;
  EXPECT_TRUE(has(o, "--ros2-octomap requires --ros2")) << o.output;
  EXPECT_TRUE(has(run({"mapper", "--help"}), "octomap_msgs/msg/Octomap"));
}

TEST_F(CliUsage, InfoListsABagsTopicsWithTheirCounts) {
  Outcome o = run({"info", ros_data("webots_range_0.db3")});
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(has(o, "format:    rosbag2 sqlite3")) << o.output;
  EXPECT_TRUE(has(o, "messages:  24374")) << o.output;
  EXPECT_TRUE(has(o, "topics:    35")) << o.output;
  std::string tof;
  for (const auto& line : lines(o.output)) {
    if (line.rfind("  /tof ", 0) == 0) tof = line;
  }
  EXPECT_NE(tof.find("809 msgs  sensor_msgs/msg/Range"), std::string::npos) << o.output;

  o = run({"info", ros_data("spot_depth_raw.bag")});
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(has(o, "format:    ROS 1 bag")) << o.output;
  EXPECT_TRUE(has(o, "topics:    4")) << o.output;
  EXPECT_TRUE(has(o, "/spot/depth/frontleft/image")) << o.output;

  o = run({"info", dataset_});
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(has(o, "kind:      dataset folder")) << o.output;
  EXPECT_TRUE(has(o, "frames:    3 frames")) << o.output;

  o = run({"info", root_.string() + "/none"});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_TRUE(has(o, "not a ROS bag")) << o.output;
}

TEST_F(CliUsage, EvalFigureWithoutAFolderPartIsWrittenWhereEvalRuns) {
  ASSERT_EQ(run({"process", dataset_, "--out", (root_ / "result").string()}).exit_code, 0);
  const Outcome o = run({"eval", "--dataset", dataset_, "--result", (root_ / "result").string(), "--figure", "fig.png"},
                        root_.string());
  EXPECT_EQ(o.exit_code, 0) << o.output;  // was: filesystem error: cannot create directories: Invalid argument []
  EXPECT_TRUE(fs::is_regular_file(root_ / "fig.png"));
}

TEST_F(CliUsage, EvalOfADatasetWithoutTruthSaysSoInsteadOfScoringZero) {
  io::DatasetInfo info;
  info.width = kSmallWidth;
  info.height = kSmallHeight;
  info.intrinsics = {30, 30, 15.5, 11.5};
  const fs::path bare = root_ / "bare";
  {
    io::DatasetWriter writer(bare.string(), info);
    for (int i = 0; i < 3; ++i) {
      writer.add_frame(i, i * 100'000'000LL, cv::Mat(kSmallHeight, kSmallWidth, CV_16UC1, cv::Scalar(1500)), cv::Mat(), cv::Mat());
    }
    writer.close();
  }
  ASSERT_EQ(run({"process", bare.string(), "--out", (root_ / "result").string()}).exit_code, 0);
  Outcome o = run({"eval", "--dataset", bare.string(), "--result", (root_ / "result").string()});
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(has(o, "no ground truth in " + bare.string())) << o.output;  // was P/R/mIoU 0.0 0.0 0.0
  EXPECT_TRUE(has(o, "result: 3 frames, 0 with glass found")) << o.output;
  EXPECT_FALSE(has(o, "[dataset]")) << "no table of zeros: " << o.output;
  o = run({"eval", "--dataset", bare.string(), "--result", (root_ / "result").string(), "--json"});
  EXPECT_TRUE(has(o, "\"ground_truth\": false, \"frames\": 3")) << o.output;
}

TEST_F(CliUsage, EchoTimeoutAfterAStreamThatEndedExitsZero) {
  const std::string domain = std::to_string(kEchoDomain);
  // Nothing at all: a failure (wrong domain, topic or transport).
  Outcome o = run({"echo", "--localhost", "--domain", domain, "--timeout", "1"});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  // A replay's three frames, then silence: the stream ended, echo succeeds. Echo's timeout also
  // bounds the wait for the first message, which includes the node's start and both discoveries:
  // 6 s was too short under the sanitizers with another test beside it (CI, 2026-12-25).
  const fs::path echo_log = root_ / "echo.log";
  const pid_t echo = spawn_process({GLASSFUSE_CLI, "echo", "--localhost", "--domain", domain, "--timeout", "12"},
                                   echo_log.string());
  ASSERT_GT(echo, 0);
  // The replay publishes DepthFrame; echo reads FusedDepth: a node between them.
  const pid_t node = spawn_process({GLASSFUSE_CLI, "node", "--localhost", "--domain", domain, "--quiet", "--duration", "30"},
                                   (root_ / "node.log").string());
  ASSERT_GT(node, 0);
  const Outcome replay = run({"replay", dataset_, "--localhost", "--domain", domain, "--wait", "15"});
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  int status = -1;
  for (int i = 0; i < 700 && ::waitpid(echo, &status, WNOHANG) == 0; ++i) ::usleep(50000);  // <= 35 s
  if (!WIFEXITED(status)) terminate_then_kill(echo, &status);
  terminate_then_kill(node);
  std::stringstream said;
  said << std::ifstream(echo_log).rdbuf();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << said.str();
  EXPECT_NE(said.str().find("the stream ended"), std::string::npos) << said.str();
}

TEST_F(CliUsage, NodeStartLineNamesTheParameterFileAndOverrides) {
  const std::string file = std::string(GLASSFUSE_CONFIG_DIR) + "/presets/preset2.yaml";
  const Outcome o = run({"node", "--localhost", "--domain", std::to_string(kNodeDomain), "--quiet", "--duration", "0.5",
                         "--params", file, "--set", "speckle.r_in=12"});
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(has(o, "parameters from " + file + ", --set speckle.r_in=12")) << o.output;
}

// `param get` of a mistyped name printed "speckle.r_inn = (not set)" before the node's refusal.
TEST_F(CliUsage, ParamGetOfAMistypedNameSaysOnlyTheRefusalWithASuggestion) {
  const std::string domain = std::to_string(kParamDomain);
  const pid_t node = spawn_process({GLASSFUSE_CLI, "node", "--localhost", "--domain", domain, "--quiet", "--duration", "30"},
                                   (root_ / "node.log").string());
  ASSERT_GT(node, 0);
  const Outcome o = run({"param", "get", "speckle.r_inn", "--localhost", "--domain", domain, "--timeout", "15"});
  terminate_then_kill(node);
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_TRUE(has(o, "refused: speckle.r_inn: no such parameter; did you mean 'speckle.r_in'?")) << o.output;
  EXPECT_FALSE(has(o, "(not set)")) << o.output;
}

}  // namespace
}  // namespace glassfuse::test
