// The `glassfuse` commands as a careless or hostile user drives them: outputs that would clobber
// inputs are refused before anything is written, and refused inputs stay far below 200 MB peak RSS
// (measured on the child process with wait4).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "dds_tools/small_dataset.hpp"
#include "glassfuse/io/map_file.hpp"
#include "support/spawn.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  double peak_rss_mb = 0;
  std::string output;
};

Outcome run(const std::vector<std::string>& args) {
  // Per process: ctest runs these tests in parallel.
  const std::string log =
      (fs::path(::testing::TempDir()) / ("glassfuse_cli_refusal_" + std::to_string(::getpid()) + ".log")).string();
  std::vector<std::string> argv{GLASSFUSE_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = spawn_process(argv, log);
  Outcome o;
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid) return o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // kB on Linux
  std::stringstream said;
  said << std::ifstream(log).rdbuf();
  o.output = said.str();
  return o;
}

std::string slurp(const fs::path& path) {
  std::stringstream s;
  s << std::ifstream(path).rdbuf();
  return s.str();
}

class CliRefusals : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("glassfuse_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    dataset_ = make_small_dataset(root_ / "dataset", {0, 100000000, 200000000});
  }
  fs::path root_;
  std::string dataset_;
};

TEST_F(CliRefusals, ProcessIntoItsOwnDatasetIsRefusedAndTheDatasetIsIntact) {
  const std::string before = slurp(fs::path(dataset_) / "frames.csv");
  for (const std::string& out : {dataset_, dataset_ + "/result", root_.string(), std::string()}) {
    const Outcome o = run({"process", dataset_, "--out", out});
    EXPECT_EQ(o.exit_code, 1) << out << ": " << o.output;
    EXPECT_EQ(slurp(fs::path(dataset_) / "frames.csv"), before) << out;
  }
  EXPECT_FALSE(fs::exists(fs::path(dataset_) / "result"));
  EXPECT_NE(run({"process", dataset_, "--out", ""}).output.find("empty path"), std::string::npos);
  EXPECT_EQ(run({"eval", "--dataset", dataset_, "--result", dataset_}).exit_code, 1);  // still a dataset, not a result
  EXPECT_EQ(run({"process", dataset_, "--out", (root_ / "result").string()}).exit_code, 0);
}

TEST_F(CliRefusals, NonEmptyOutIsRefusedUnlessOverwriteWhichLeavesNoStaleFiles) {
  const fs::path out = root_ / "result";
  ASSERT_EQ(run({"process", dataset_, "--out", out.string()}).exit_code, 0);
  std::ofstream(out / "mask" / "000099.png") << "stale";
  const Outcome again = run({"process", dataset_, "--out", out.string()});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("--overwrite"), std::string::npos) << again.output;
  EXPECT_EQ(run({"process", dataset_, "--out", out.string(), "--overwrite"}).exit_code, 0);
  EXPECT_FALSE(fs::exists(out / "mask" / "000099.png"));
  EXPECT_TRUE(fs::exists(out / "mask" / "000002.png"));
}

TEST_F(CliRefusals, EvalFigureNeverOverwritesAnInput) {
  const fs::path result = root_ / "result";
  ASSERT_EQ(run({"process", dataset_, "--out", result.string()}).exit_code, 0);
  const fs::path depth = fs::path(dataset_) / "depth" / "000000.png";
  const std::string before = slurp(depth);
  const Outcome o = run({"eval", "--dataset", dataset_, "--result", result.string(), "--figure", depth.string()});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("lies inside the input"), std::string::npos) << o.output;
  EXPECT_EQ(slurp(depth), before);
  EXPECT_EQ(run({"eval", "--dataset", dataset_, "--result", result.string(), "--figure", (root_ / "f.png").string()}).exit_code, 0);
}

TEST_F(CliRefusals, BadInputsLeaveNoOutputFolderBehind) {
  // fx <= 0: refused at open, before the result folder exists (it used to fail at frame 0).
  std::string meta = slurp(fs::path(dataset_) / "dataset.yaml");
  meta.replace(meta.find("fx: 30"), 6, "fx: -1");
  std::ofstream(fs::path(dataset_) / "dataset.yaml") << meta;
  const Outcome o = run({"process", dataset_, "--out", (root_ / "result").string()});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("'fx' must be > 0"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(root_ / "result"));
}

// eval of one dataset/result pair reports what the result folder says of itself: the median of its
// rows' processing_us and the confirmed panes of its map.yaml (both printed as 0 before).
using CliEval = CliRefusals;
TEST_F(CliEval, OneResultsJsonCarriesItsOwnProcessingTimeAndConfirmedPanes) {
  const fs::path result = root_ / "result";
  ASSERT_EQ(run({"process", dataset_, "--out", result.string()}).exit_code, 0);
  io::MapFile map;
  for (uint32_t id : {1u, 2u}) {
    io::MapFilePane pane;
    pane.id = id;
    pane.confirmed = id == 1;  // one confirmed, one tentative
    pane.observations = 3;
    pane.offset = 2.0;
    pane.polygon = {{0, 0, 2}, {1, 0, 2}, {1, 1, 2}};
    map.panes.push_back(pane);
  }
  io::write_map_file((result / "map.yaml").string(), map);
  const Outcome o = run({"eval", "--dataset", dataset_, "--result", result.string(), "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("\"panes_confirmed\": 1,"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("\"median_processing_us\": 0,"), std::string::npos) << o.output;
}

// --no-shm only narrows --localhost; alone it would silently mean the QoS file's transports.
TEST_F(CliRefusals, NoShmWithoutLocalhostIsRefused) {
  const Outcome o = run({"record", (root_ / "recorded").string(), "--no-shm", "--duration", "1"});
  EXPECT_NE(o.exit_code, 0);
  EXPECT_NE(o.output.find("--no-shm requires --localhost"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(root_ / "recorded"));
}

// A 927-byte alias bomb grew `process --config` to 12.4 GB in 60 s and `node --params` to 2.6 GB.
TEST_F(CliRefusals, AliasBombIsRefusedWithinAFewMegabytes) {
  std::string bomb = "glassfuse:\n  ros__parameters:\n    preset: preset3\na: &a [\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\"]\n";
  for (char c = 'b'; c <= 'i'; ++c) {
    bomb += std::string(1, c) + ": &" + c + " [";
    for (int i = 0; i < 9; ++i) bomb += std::string(i ? "," : "") + "*" + static_cast<char>(c - 1);
    bomb += "]\n";
  }
  const fs::path file = root_ / "bomb.yaml";
  std::ofstream(file) << bomb;
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"process", dataset_, "--out", (root_ / "result").string(), "--config", file.string()},
           {"node", "--localhost", "--domain", "140", "--params", file.string(), "--duration", "1"}}) {
    const Outcome o = run(args);
    EXPECT_EQ(o.exit_code, 1) << args[0] << ": " << o.output;
    EXPECT_NE(o.output.find("aliases"), std::string::npos) << o.output;
    EXPECT_LT(o.peak_rss_mb, 200.0) << args[0];
  }
  EXPECT_FALSE(fs::exists(root_ / "result"));
}

// A 20000x20000 PNG: 856 MB decoded before it was refused; now refused from its header.
TEST_F(CliRefusals, HugePngIsRefusedWithoutDecodingIt) {
  // A small PNG whose header claims 20000x20000 (a real one would cost this test 800 MB to make).
  std::vector<uint8_t> png;
  cv::imencode(".png", cv::Mat(24, 32, CV_16UC1, cv::Scalar(0)), png);
  for (int i = 0; i < 4; ++i) png[16 + i] = png[20 + i] = static_cast<uint8_t>(20000u >> (24 - 8 * i));
  std::ofstream(fs::path(dataset_) / "depth" / "000001.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  const Outcome o = run({"process", dataset_, "--out", (root_ / "result").string()});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("20000x20000 does not match"), std::string::npos) << o.output;
  EXPECT_LT(o.peak_rss_mb, 200.0);
  EXPECT_FALSE(fs::exists(root_ / "result"));
}

// Issue 27. `export --mcap FILE` replaced any FILE, even the dataset's own frames.csv (the dataset
// was then unreadable), and as root /dev/full. Now one output rule for every command.
TEST_F(CliRefusals, ExportNeverReplacesAFileItDidNotWrite) {
  const std::string frames = slurp(fs::path(dataset_) / "frames.csv");
  Outcome o = run({"export", dataset_, "--mcap", dataset_ + "/frames.csv", "--overwrite"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("lies inside the input"), std::string::npos) << o.output;
  EXPECT_EQ(slurp(fs::path(dataset_) / "frames.csv"), frames);
  const fs::path user = root_ / "notes.mcap";
  std::ofstream(user) << "a user's file";
  o = run({"export", dataset_, "--mcap", user.string()});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("exists; choose a new name or pass --overwrite"), std::string::npos) << o.output;
  o = run({"export", dataset_, "--mcap", user.string(), "--overwrite"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("not a file glassfuse wrote"), std::string::npos) << o.output;
  EXPECT_EQ(slurp(user), "a user's file");
  o = run({"export", dataset_, "--mcap", "/dev/full", "--overwrite"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("not a regular file"), std::string::npos) << o.output;
  const fs::path ours = root_ / "flight.mcap";
  EXPECT_EQ(run({"export", dataset_, "--mcap", ours.string()}).exit_code, 0);
  EXPECT_EQ(run({"export", dataset_, "--mcap", ours.string()}).exit_code, 1);
  EXPECT_EQ(run({"export", dataset_, "--mcap", ours.string(), "--overwrite"}).exit_code, 0);  // its own: replaced
}

// `process --overwrite` on a folder holding a dataset one level down and a user's notes.txt
// removed both.
TEST_F(CliRefusals, OverwriteRemovesOnlyWhatGlassfuseWrote) {
  const fs::path out = root_ / "result";
  ASSERT_EQ(run({"process", dataset_, "--out", out.string()}).exit_code, 0);
  EXPECT_TRUE(fs::exists(out / ".glassfuse-manifest"));
  std::ofstream(out / "notes.txt") << "mine";
  Outcome o = run({"process", dataset_, "--out", out.string(), "--overwrite"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("holds 'notes.txt', which glassfuse did not write"), std::string::npos) << o.output;
  EXPECT_EQ(slurp(out / "notes.txt"), "mine");
  EXPECT_TRUE(fs::exists(out / "frames.csv"));  // nothing removed
  const fs::path folder = root_ / "flights";
  fs::create_directories(folder);
  fs::copy(dataset_, folder / "flight1", fs::copy_options::recursive);
  std::ofstream(folder / "notes.txt") << "mine";
  o = run({"process", dataset_, "--out", folder.string(), "--overwrite"});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_TRUE(fs::exists(folder / "flight1" / "frames.csv"));
  EXPECT_TRUE(fs::exists(folder / "notes.txt"));
}

// `map` refused a NaN in scene.yaml after it had processed the dataset into OUT/result, and left it.
TEST_F(CliRefusals, MapLeavesNoPartialOutputWhenItRefuses) {
  std::ofstream(fs::path(dataset_) / "poses.csv") << "stamp_ns,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n200000000,0,0,0,0,0,0,1\n";
  std::ofstream(fs::path(dataset_) / "scene.yaml")
      << "format: glassfuse-scene\nversion: 1\nobjects:\n  - {name: p, kind: rectangle, material: glass, centre: [.nan, 0, 2], size: [1, 1, 0]}\n";
  const Outcome o = run({"map", dataset_, "--out", (root_ / "maps").string()});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("must be finite"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(root_ / "maps")) << "a refused map left " << (root_ / "maps");
}

// eval scored a result made from another dataset (100 / 98.2 against the wrong flight).
TEST_F(CliRefusals, AResultOfAnotherDatasetIsRefusedUnlessForcePair) {
  // Same stamps, other depth: what two simulated flights of one trajectory look like.
  const std::string other = make_small_dataset(root_ / "other", {0, 100000000, 200000000});
  cv::imwrite((fs::path(other) / "depth" / "000001.png").string(), cv::Mat(kSmallHeight, kSmallWidth, CV_16UC1, cv::Scalar(900)));
  const fs::path result = root_ / "result";
  ASSERT_EQ(run({"process", other, "--out", result.string()}).exit_code, 0);
  EXPECT_TRUE(fs::exists(result / "dataset_id"));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"eval", "--dataset", dataset_, "--result", result.string()},
        std::vector<std::string>{"export", dataset_, "--mcap", (root_ / "x.mcap").string(), "--result", result.string()}}) {
    Outcome o = run(args);
    EXPECT_EQ(o.exit_code, 1) << args[0];
    EXPECT_NE(o.output.find("was made from dataset"), std::string::npos) << o.output;
    std::vector<std::string> forced = args;
    forced.emplace_back("--force-pair");
    o = run(forced);
    EXPECT_EQ(o.exit_code, 0) << args[0] << ": " << o.output;
  }
  EXPECT_EQ(run({"eval", "--dataset", other, "--result", result.string()}).exit_code, 0);
}

// Errors echoed a 900 KB "header" to stderr; fixed-name files that are symbolic links out of the
// dataset were followed and their first line echoed.
TEST_F(CliRefusals, EchoedValuesAreCutAndFixedNameFilesStayInTheDataset) {
  const std::string frames = slurp(fs::path(dataset_) / "frames.csv");
  std::ofstream(fs::path(dataset_) / "frames.csv") << std::string(900000, 'A') << "\n";
  Outcome o = run({"process", dataset_, "--out", (root_ / "result").string()});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_LT(o.output.size(), 2000u);
  EXPECT_NE(o.output.find("... (900000 bytes)"), std::string::npos) << o.output.substr(0, 500);
  std::ofstream(fs::path(dataset_) / "frames.csv") << frames;
  fs::remove(fs::path(dataset_) / "sonar.csv");
  fs::create_symlink("/etc/passwd", fs::path(dataset_) / "sonar.csv");
  o = run({"process", dataset_, "--out", (root_ / "result").string()});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("leads outside the folder"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("root:"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(root_ / "result"));
}

// `import` of a FIFO waited for ever for a writer.
TEST_F(CliRefusals, ImportOfAFifoIsRefusedNotAHang) {
  const fs::path fifo = root_ / "flight.bag";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string log = (root_ / "fifo.log").string();
  const pid_t pid = spawn_process({GLASSFUSE_CLI, "import", fifo.string(), "--out", (root_ / "ds").string(), "--depth", "/d",
                                   "--intrinsics", "5,5,3,2"},
                                  log);
  int status = 0;
  ASSERT_TRUE(wait_or_stop(pid, std::chrono::seconds(10), status)) << "import of a FIFO hung";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1);
  EXPECT_NE(slurp(log).find("not a regular file"), std::string::npos) << slurp(log);
  EXPECT_FALSE(fs::exists(root_ / "ds"));
}

}  // namespace
}  // namespace glassfuse::test
