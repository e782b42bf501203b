// Replay stops when asked at any moment, and a stamp jump is skipped instead of slept.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>

#include "DepthFramePubSubTypes.h"
#include "dds/loopback.hpp"
#include "dds_tools/small_dataset.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds_tools/dataset_replayer.hpp"
#include "support/spawn.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr int kReplayDomain = 139;  // this file's own

fs::path temp(const std::string& name) { return fs::path(::testing::TempDir()) / ("glassfuse_replay_" + name); }

// Runs a replay on its own thread into a local DepthFrame reader; `stop_after` (if > 0) asks it to stop.
struct ReplayRun {
  dds_tools::ReplayStats stats;
  std::chrono::milliseconds took{0};
  size_t received = 0;
};

ReplayRun replay_with_reader(const io::Dataset& dataset, dds_tools::ReplayOptions options,
                             std::chrono::milliseconds stop_after) {
  dds::Participant sensors(loopback_options(kReplayDomain)), node(loopback_options(kReplayDomain));
  Inbox<msg::DepthFrame> inbox;
  dds::Reader<msg::DepthFrame, msg::DepthFramePubSubType> reader(node, options.depth_topic, "depth_reader",
                                                                 [&](msg::DepthFrame&& f) { inbox.push(std::move(f)); });
  std::atomic<bool> stop{false};
  options.stop = &stop;
  const auto start = std::chrono::steady_clock::now();
  auto done = std::async(std::launch::async, [&] { return dds_tools::replay_dataset(sensors, dataset, options); });
  if (stop_after.count() > 0) {
    std::this_thread::sleep_for(stop_after);
    stop.store(true);
  }
  // Bounded: a replay that hangs is stopped and reported, never waited for.
  if (done.wait_for(20s) != std::future_status::ready) {
    stop.store(true);
    ADD_FAILURE() << "replay did not finish within 20 s";
  }
  ReplayRun run;
  run.stats = done.get();
  run.took = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start);
  run.received = inbox.wait_for(run.stats.frames, 2s);
  return run;
}

// One frame's stamp moved back by 1e17 ns: before, replay slept 11+ minutes for it.
TEST(ReplaySafety, StampJumpIsReportedAndSkipped) {
  const int64_t t0 = 1700000000000000000LL;
  const io::Dataset dataset = io::Dataset::open(
      make_small_dataset(temp("jump"), {t0, t0 + 100000000, t0 + 200000000 - 100000000000000000LL, t0 + 300000000}));
  const ReplayRun run = replay_with_reader(dataset, {}, 0ms);
  EXPECT_EQ(run.stats.frames, 4u);
  EXPECT_GE(run.received, 3u);  // best effort: the first frame may beat the reader's side of discovery
  EXPECT_EQ(run.stats.gaps_skipped, 1u);
  EXPECT_NEAR(run.stats.largest_gap_s, 1e8, 1);
  // Three recorded gaps of 0.1 s, or one period for the skipped one: well under a second.
  EXPECT_LT(run.took.count(), 5000);
}

TEST(ReplaySafety, SlowRateStopsWithinASliceWhenAsked) {
  const io::Dataset dataset = io::Dataset::open(make_small_dataset(temp("slow"), {0, 100000000, 200000000}));
  dds_tools::ReplayOptions options;
  options.rate_hz = 0.01;  // 100 s between frames
  const ReplayRun run = replay_with_reader(dataset, options, 500ms);
  EXPECT_EQ(run.stats.frames, 1u);
  EXPECT_LT(run.took.count(), 500 + 2000);  // the stop is seen within one 50 ms slice, plus DDS teardown
}

TEST(ReplaySafety, CtrlCEndsTheWaitForASubscriber) {
  const std::string dataset = make_small_dataset(temp("wait"), {0, 100000000});
  const std::string log = temp("wait.log").string();
  const pid_t pid = spawn_process({GLASSFUSE_CLI, "replay", dataset, "--localhost", "--domain", std::to_string(kReplayDomain + 1),
                                   "--wait", "20"}, log);
  ASSERT_GT(pid, 0);
  // Started and waiting (start-up takes 0.1 s idle, seconds on a loaded machine).
  const auto started = std::chrono::steady_clock::now();
  auto said_so_far = [&] {
    std::stringstream text;  // a fresh stream each time: reading an empty file sets failbit
    text << std::ifstream(log).rdbuf();
    return text.str();
  };
  while (said_so_far().find("waiting up to 20 s") == std::string::npos && std::chrono::steady_clock::now() - started < 20s) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_NE(said_so_far().find("waiting up to 20 s"), std::string::npos) << said_so_far();
  std::this_thread::sleep_for(200ms);
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  if (!wait_or_stop(pid, 5s, status)) FAIL() << "replay ignored SIGINT while waiting for a subscriber";
  std::stringstream said;
  said << std::ifstream(log).rdbuf();
  ASSERT_TRUE(WIFEXITED(status)) << said.str();
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(said.str().find("stopped while waiting"), std::string::npos) << said.str();
}

}  // namespace
}  // namespace glassfuse::test
