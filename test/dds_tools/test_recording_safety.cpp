// Crash-safe recording with a real child process: `glassfuse record` killed with SIGKILL at random
// moments always leaves a folder `glassfuse eval` reads; SIGHUP and SIGQUIT close it like SIGINT;
// a second writer or a sequence restart never overwrites a file.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "FusedDepthPubSubTypes.h"
#include "dds/loopback.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/dds_tools/fused_recorder.hpp"
#include "glassfuse/dds_tools/run_tracker.hpp"
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/dataset_id.hpp"
#include "dds_tools/small_dataset.hpp"
#include "support/spawn.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// This file's own; ctest runs its tests in parallel, so each test that publishes has its own.
constexpr int kDomain = 137;
constexpr int kSignalDomain = 141;
constexpr int kRecordDatasetDomain = 143;  // record --dataset
constexpr int kWidth = kSmallWidth, kHeight = kSmallHeight;
const char* const kTopic = "glassfuse/fused_depth";

msg::FusedDepth fused_message(uint64_t seq) {
  msg::FusedDepth m;
  m.header().seq(seq);
  m.header().stamp().sec(static_cast<int32_t>(seq));
  m.width(kWidth);
  m.height(kHeight);
  m.encoding("16UC1");
  m.step(kWidth * 2);
  m.depth().assign(kWidth * kHeight * 2, 0x10);
  m.glass_mask().assign(kWidth * kHeight, seq % 2 == 0 ? 255 : 0);
  return m;
}

// Publishes FusedDepth at ~200 Hz from seq 0 on, as a node would, until destroyed.
class FusedPublisher {
 public:
  explicit FusedPublisher(dds::Participant& participant) : writer_(participant, kTopic, "fused_writer") {
    thread_ = std::thread([this] {
      while (!stop_.load()) {
        writer_.write(fused_message(seq_.fetch_add(1)));
        std::this_thread::sleep_for(5ms);
      }
    });
  }
  ~FusedPublisher() {
    stop_.store(true);
    thread_.join();
  }
  void restart_sequence() { seq_.store(0); }
 private:
  dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType> writer_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> seq_{0};
  std::thread thread_;
};

int run_eval(const std::string& dataset, const std::string& result, const std::string& log) {
  const pid_t pid = spawn_process({GLASSFUSE_CLI, "eval", "--dataset", dataset, "--result", result, "--missing-as-empty"}, log);
  int status = 0;
  if (pid < 0 || !wait_or_stop(pid, 10s, status)) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `no_shm`: for records this test kills with SIGKILL. A process killed inside Fast DDS 2.9's
// shared-memory transport can leave a port locked, and every later participant that opens that
// port waits without end (measured: the SIGKILL test hung in CI and then in every run here, in
// SharedMemTransport::CreateInputChannelResource; after the files no process used were removed,
// 20 runs in a row passed). What this test checks is the folder on disk, not the transport.
pid_t spawn_record(const fs::path& dir, const std::string& log, int domain = kDomain, bool no_shm = false) {
  std::vector<std::string> args{GLASSFUSE_CLI, "record", dir.string(), "--localhost", "--domain", std::to_string(domain)};
  if (no_shm) args.emplace_back("--no-shm");
  return spawn_process(args, log);
}

class RecordingSafety : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Per process: ctest runs this suite's tests in parallel processes, each with its own folder.
    root_ = new fs::path(fs::path(::testing::TempDir()) / ("glassfuse_record_safety_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    std::vector<int64_t> stamps(400);
    for (size_t i = 0; i < stamps.size(); ++i) stamps[i] = static_cast<int64_t>(i) * 5000000;
    // Frame i is what fused_message(i) describes, so eval scores recordings against it.
    dataset_ = new std::string(make_small_dataset(*root_ / "dataset", stamps));
  }
  static void TearDownTestSuite() {
    delete root_;
    delete dataset_;
  }
  static fs::path* root_;
  static std::string* dataset_;
};
fs::path* RecordingSafety::root_ = nullptr;
std::string* RecordingSafety::dataset_ = nullptr;

// Waits until the child's log holds `text` (its start-up takes 0.1 s idle, seconds on a loaded machine).
bool wait_for_log(const std::string& log, const std::string& text, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (slurp(log).find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

TEST_F(RecordingSafety, KilledAtRandomMomentsEveryFolderIsAReadableResult) {
  const unsigned seed = std::random_device{}();
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> streaming_ms(0, 300);
  auto startup = std::chrono::milliseconds(200);  // measured below, for kills during start-up
  int with_rows = 0;
  for (int rep = 0; rep < 20; ++rep) {
    const fs::path dir = *root_ / ("killed_" + std::to_string(rep));
    const std::string log = (*root_ / ("record_" + std::to_string(rep) + ".log")).string();
    // A fresh publisher (participant and writer) per rep, from seq 0: a recorder killed before
    // stays matched to the old writer until its lease ends, and the writer keeps sending to its
    // dead ports. One writer for all 20 reps: CI's loaded run had rows in only 7 folders, and the
    // test took 44 s here beside two CPU hogs; a fresh writer per rep: 22 s.
    dds::Participant participant(loopback_options(kDomain, dds::TransportMode::kUdpLoopbackOnly));
    FusedPublisher publisher(participant);
    const auto spawned = std::chrono::steady_clock::now();
    const pid_t pid = spawn_record(dir, log, kDomain, /*no_shm=*/true);
    ASSERT_GT(pid, 0);
    // One kill in four lands anywhere in start-up; the others while frames stream in.
    int wait = 0;
    if (rep % 4 == 0) {
      wait = std::uniform_int_distribution<int>(0, static_cast<int>(startup.count()))(random);
      std::this_thread::sleep_for(std::chrono::milliseconds(wait));
    } else {
      ASSERT_TRUE(wait_for_log(log, "recording into", 20s)) << slurp(log);
      startup = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - spawned);
      // Discovery can take a while on a loaded machine: kill once rows stream in (or after 5 s:
      // the folder must be readable either way).
      wait_for_log((dir / "frames.csv").string(), "\n0,", 5s);
      wait = streaming_ms(random);
      std::this_thread::sleep_for(std::chrono::milliseconds(wait));
    }
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    // Killed before the folder was made: nothing exists, which is no damage either.
    if (!fs::exists(dir)) {
      EXPECT_EQ(rep % 4, 0) << "the folder exists once record says so";
      continue;
    }
    size_t rows = 0;
    ASSERT_NO_THROW(rows = io::read_result(dir.string()).size()) << "rep " << rep << " seed " << seed << " after " << wait << " ms";
    with_rows += rows > 0;
    const std::string eval_log = (*root_ / ("eval_" + std::to_string(rep) + ".log")).string();
    EXPECT_EQ(run_eval(*dataset_, dir.string(), eval_log), 0)
        << "rep " << rep << " seed " << seed << " killed after " << wait << " ms, " << rows << " rows: " << slurp(eval_log);
  }
  // Most kills land mid-recording, with rows on disk.
  EXPECT_GE(with_rows, 10) << "seed " << seed;
}

TEST_F(RecordingSafety, HangupAndQuitCloseTheRecordingCleanly) {
  dds::Participant participant(loopback_options(kSignalDomain));
  FusedPublisher publisher(participant);
  for (int signal : {SIGHUP, SIGQUIT, SIGINT}) {
    const fs::path dir = *root_ / ("signal_" + std::to_string(signal));
    const std::string log = (*root_ / ("signal_" + std::to_string(signal) + ".log")).string();
    publisher.restart_sequence();
    const pid_t pid = spawn_record(dir, log, kSignalDomain);
    ASSERT_GT(pid, 0);
    const auto until = std::chrono::steady_clock::now() + 10s;
    size_t rows = 0;
    while (rows < 5 && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(20ms);
      try {
        rows = io::read_result(dir.string()).size();
      } catch (const io::DatasetError&) {
        rows = 0;  // not created yet
      }
    }
    ASSERT_GE(rows, 5u) << slurp(log);
    ASSERT_EQ(::kill(pid, signal), 0);
    int status = 0;
    ASSERT_TRUE(wait_or_stop(pid, 10s, status)) << "record did not stop on signal " << signal;
    ASSERT_TRUE(WIFEXITED(status)) << "signal " << signal << " killed record instead of closing it";
    EXPECT_EQ(WEXITSTATUS(status), 0) << slurp(log);
    const std::string said = slurp(log);
    EXPECT_NE(said.find("recorded "), std::string::npos) << said;
    EXPECT_EQ(run_eval(*dataset_, dir.string(), log + ".eval"), 0) << slurp(log + ".eval");
  }
}

TEST_F(RecordingSafety, RecordRefusesADatasetFolderInsteadOfOverwritingIt) {
  const std::string log = (*root_ / "into_dataset.log").string();
  const std::string before = slurp(*dataset_ + "/frames.csv");
  const pid_t pid = spawn_process({GLASSFUSE_CLI, "record", *dataset_, "--localhost", "--domain", std::to_string(kDomain),
                                   "--duration", "1"}, log);
  int status = 0;
  ASSERT_TRUE(wait_or_stop(pid, 10s, status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(slurp(log).find("exists and is not empty"), std::string::npos) << slurp(log);
  EXPECT_EQ(slurp(*dataset_ + "/frames.csv"), before);
}

// Two publishers at once (two replays into one record) and a restarted one: every message gets its
// own row and files; the runs are told apart and said.
TEST_F(RecordingSafety, SecondWriterAndSequenceRestartNeverOverwrite) {
  dds::Participant recorder_side(loopback_options(kDomain + 1));
  const fs::path dir = *root_ / "two_writers";
  dds_tools::FusedRecorder recorder(recorder_side, kTopic, dir.string());
  dds::Participant a_side(loopback_options(kDomain + 1)), b_side(loopback_options(kDomain + 1));
  dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType> a(a_side, kTopic, "fused_writer"), b(b_side, kTopic, "fused_writer");
  ASSERT_TRUE(a.wait_for_readers(1, 5s));
  ASSERT_TRUE(b.wait_for_readers(1, 5s));
  for (uint64_t seq = 0; seq < 5; ++seq) {
    ASSERT_TRUE(a.write(fused_message(seq)));
    ASSERT_TRUE(b.write(fused_message(seq)));
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(recorder.wait_for(10, 5s));
  for (uint64_t seq = 0; seq < 3; ++seq) {  // writer a restarts its sequence
    ASSERT_TRUE(a.write(fused_message(seq)));
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(recorder.wait_for(13, 5s));
  recorder.close();
  EXPECT_EQ(recorder.runs(), "3 runs (2 writers, 1 sequence restart)");
  const auto rows = io::read_result(dir.string());
  ASSERT_EQ(rows.size(), 13u);
  std::set<std::string> files;
  std::map<int64_t, int> per_run;
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].index, static_cast<int64_t>(i));  // the recorder numbers rows itself
    files.insert(rows[i].mask);
    ++per_run[rows[i].run];
  }
  EXPECT_EQ(files.size(), 13u);
  EXPECT_EQ(per_run, (std::map<int64_t, int>{{0, 5}, {1, 5}, {2, 3}}));
  // eval refuses to guess which run to score, and says why.
  const std::string log = (*root_ / "two_writers_eval.log").string();
  EXPECT_EQ(run_eval(*dataset_, dir.string(), log), 1);
  EXPECT_NE(slurp(log).find("more than one run"), std::string::npos) << slurp(log);
}

TEST(RunTracker, NumbersRunsByWriterAndRestart) {
  dds_tools::RunTracker runs;
  EXPECT_EQ(runs.run_of(0, "a"), 0);
  EXPECT_EQ(runs.run_of(1, "a"), 0);
  EXPECT_EQ(runs.run_of(0, "b"), 1);
  EXPECT_EQ(runs.run_of(2, "a"), 0);
  EXPECT_EQ(runs.run_of(2, "a"), 2);  // a repeated seq: a restart, its files must not collide
  EXPECT_EQ(runs.run_of(1, "b"), 1);
  EXPECT_EQ(runs.summary(), "3 runs (2 writers, 1 sequence restart)");
  dds_tools::RunTracker one;
  one.run_of(5, "a");
  EXPECT_EQ(one.summary(), "1 run");
}


// Issue 27's leftover: a recording named no dataset, so eval/export/map scored it against any.
// `record --dataset D` names D when every row's seq is a frame index of D; a recording of D paired
// with another dataset (same stamps, another depth image) is then refused unless --force-pair,
// and a recording whose seqs D does not have names none and exits 1.
TEST_F(RecordingSafety, ARecordingNamesItsDatasetAndAnotherIsRefusedUnlessForcePair) {
  std::vector<int64_t> stamps(400);
  for (size_t i = 0; i < stamps.size(); ++i) stamps[i] = static_cast<int64_t>(i) * 5000000;
  const std::string other = make_small_dataset(*root_ / "other_flight", stamps);
  cv::imwrite(other + "/depth/000001.png", cv::Mat(kHeight, kWidth, CV_16UC1, cv::Scalar(900)));
  const std::string tiny = make_small_dataset(*root_ / "tiny_flight", {0, 5000000, 10000000});
  dds::Participant node_side(loopback_options(kRecordDatasetDomain));
  // As replay + node would: seqs first_seq, first_seq + 1, ... once the recorder listens.
  const auto record = [&](const std::string& name, const std::string& dataset, uint64_t first_seq, int& exit_code) {
    const fs::path dir = *root_ / name;
    const std::string log = (*root_ / (name + ".log")).string();
    const pid_t pid = spawn_process({GLASSFUSE_CLI, "record", dir.string(), "--localhost", "--domain",
                                     std::to_string(kRecordDatasetDomain), "--dataset", dataset, "--count", "20", "--duration", "20"},
                                    log);
    dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType> node(node_side, kTopic, "fused_writer");
    if (node.wait_for_readers(1, 20s)) {
      for (uint64_t seq = first_seq; seq < first_seq + 40; ++seq) {
        node.write(fused_message(seq));
        std::this_thread::sleep_for(5ms);
      }
    }
    int status = 0;
    exit_code = -1;
    if (pid >= 0 && wait_or_stop(pid, 30s, status) && WIFEXITED(status)) exit_code = WEXITSTATUS(status);
    return std::make_pair(dir, slurp(log));
  };
  int code = -1;
  // Not a structured binding: C++17 lambdas (the eval below) cannot capture one, and clang refuses.
  const auto recording = record("of_dataset", *dataset_, 0, code);
  const auto& recorded = recording.first;
  const std::string& said = recording.second;
  ASSERT_EQ(code, 0) << said;
  EXPECT_EQ(io::read_dataset_id(recorded.string()), io::dataset_id(io::Dataset::open(*dataset_))) << said;
  EXPECT_NE(io::read_dataset_id(recorded.string()), io::dataset_id(io::Dataset::open(other)));
  const std::string log = (*root_ / "paired.log").string();
  const auto eval = [&](const std::string& dataset, bool force) {
    std::vector<std::string> args{GLASSFUSE_CLI, "eval", "--dataset", dataset, "--result", recorded.string(), "--missing-as-empty"};
    if (force) args.emplace_back("--force-pair");
    const pid_t pid = spawn_process(args, log);
    int status = 0;
    if (pid < 0 || !wait_or_stop(pid, 30s, status) || !WIFEXITED(status)) return -1;
    return WEXITSTATUS(status);
  };
  EXPECT_EQ(eval(other, false), 1);
  EXPECT_NE(slurp(log).find("was made from dataset"), std::string::npos) << slurp(log);
  EXPECT_EQ(eval(other, true), 0) << slurp(log);
  EXPECT_EQ(eval(*dataset_, false), 0) << slurp(log);

  // Seqs 10..49: none of them is a frame of the 3-frame flight.
  const auto [foreign, foreign_said] = record("not_of_tiny", tiny, 10, code);
  EXPECT_EQ(code, 1) << foreign_said;
  EXPECT_EQ(io::read_dataset_id(foreign.string()), "");
  EXPECT_NE(foreign_said.find("is not a recording of it"), std::string::npos) << foreign_said;
}

}  // namespace
}  // namespace glassfuse::test
