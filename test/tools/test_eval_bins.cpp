// eval's bins (distance / angle from truth.csv) and the suite's override sets, on hand-made
// folders whose scores are known exactly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/frame_truth.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/suite.hpp"

namespace glassfuse {
namespace {

namespace fs = std::filesystem;

// Four 10x10 frames, the left half glass: 0.6 m (perfect mask), 0.8 m (nothing predicted),
// 1.2 m (the glass plus 25 pixels outside it), and one without a pane in view.
struct Folders {
  fs::path dataset, result;
};

Folders make_folders(const std::string& name) {
  const fs::path root = fs::path(::testing::TempDir()) / name;
  fs::remove_all(root);
  io::DatasetInfo info;
  info.width = info.height = 10;
  info.intrinsics = {10, 10, 4.5, 4.5};
  io::DatasetWriter dataset((root / "dataset").string(), info);
  io::ResultWriter result((root / "result").string());
  cv::Mat glass(10, 10, CV_8UC1, cv::Scalar(0));
  glass(cv::Rect(0, 0, 5, 10)).setTo(255);
  const cv::Mat depth(10, 10, CV_16UC1, cv::Scalar(1000));
  std::vector<sim::FrameTruth> truth(4);
  const double distances[] = {0.6, 0.8, 1.2};
  for (int i = 0; i < 4; ++i) {
    const cv::Mat gt = i < 3 ? glass : cv::Mat(10, 10, CV_8UC1, cv::Scalar(0));
    dataset.add_frame(i, i * 100'000'000LL, depth, gt, cv::Mat());
    cv::Mat predicted = i == 0 ? glass.clone() : cv::Mat(10, 10, CV_8UC1, cv::Scalar(0));
    if (i == 2) {
      glass.copyTo(predicted);
      predicted(cv::Rect(5, 0, 5, 5)).setTo(255);
    }
    result.add(i, i * 100'000'000LL, depth, predicted, i == 1 ? 0 : 1, 100);
    truth[static_cast<size_t>(i)].index = i;
    if (i < 3) {
      truth[static_cast<size_t>(i)].pane = "pane";
      truth[static_cast<size_t>(i)].pane_object = 0;
      truth[static_cast<size_t>(i)].distance_m = distances[i];
      truth[static_cast<size_t>(i)].yaw_deg = i == 2 ? -12.0 : 3.0;
      truth[static_cast<size_t>(i)].speckle = i != 1;
    }
  }
  dataset.close();
  result.close();
  io::write_frame_truth((root / "dataset").string(), truth);
  return {root / "dataset", root / "result"};
}

TEST(EvalBins, DistanceBinsPoolTheirOwnFramesOnly) {
  const Folders f = make_folders("glassfuse_eval_bins_distance");
  const io::Dataset dataset = io::Dataset::open(f.dataset.string());
  const tools::BinnedScores b = tools::evaluate_binned(dataset, f.result.string(), tools::BinAxis::kDistance, 0.5);
  ASSERT_EQ(b.bins.size(), 2u);  // [0.5, 1.0) and [1.0, 1.5); the glass-free frame is in none
  EXPECT_DOUBLE_EQ(b.bins[0].low, 0.5);
  EXPECT_EQ(b.bins[0].frames, (std::vector<int>{0, 1}));
  EXPECT_EQ(b.bins[0].speckle_frames, 1);
  EXPECT_DOUBLE_EQ(b.bins[0].scores.recall, 0.5);     // 50 of 100 glass pixels
  EXPECT_DOUBLE_EQ(b.bins[0].scores.precision, 1.0);
  EXPECT_DOUBLE_EQ(b.bins[0].scores.miou, 0.5);       // IoU 1 and 0
  EXPECT_DOUBLE_EQ(b.bins[0].outside, 0.0);
  EXPECT_DOUBLE_EQ(b.bins[1].scores.recall, 1.0);
  EXPECT_DOUBLE_EQ(b.bins[1].outside, 25.0 / 75.0);  // 25 of 75 filled pixels are not glass
  EXPECT_DOUBLE_EQ(b.bins[1].worst_outside, 25.0 / 75.0);
  EXPECT_DOUBLE_EQ(b.bins[1].scores.miou, 50.0 / 75.0);
}

TEST(EvalBins, YawBinsUseTheAbsoluteAngleAndGapsAreEmptyBins) {
  const Folders f = make_folders("glassfuse_eval_bins_yaw");
  const io::Dataset dataset = io::Dataset::open(f.dataset.string());
  const tools::BinnedScores b = tools::evaluate_binned(dataset, f.result.string(), tools::BinAxis::kYaw, 5.0);
  ASSERT_EQ(b.bins.size(), 3u);  // [0, 5): frames 0, 1; [5, 10): none; [10, 15): frame 2 at -12 deg
  EXPECT_EQ(b.bins[0].frames.size(), 2u);
  EXPECT_TRUE(b.bins[1].frames.empty());
  EXPECT_EQ(b.bins[2].frames, (std::vector<int>{2}));
  const std::string table = [&] {
    tools::SuiteResult r;
    r.row.id = r.row.label = "hand-made";
    r.binned = b;
    return tools::format_bin_tables({r});
  }();
  EXPECT_NE(table.find("10.0-15.0"), std::string::npos) << table;
}

TEST(EvalBins, DatasetWithoutTruthIsRefusedForBinning) {
  const Folders f = make_folders("glassfuse_eval_bins_no_truth");
  fs::remove(f.dataset / "truth.csv");
  const io::Dataset dataset = io::Dataset::open(f.dataset.string());
  EXPECT_THROW(tools::evaluate_binned(dataset, f.result.string(), tools::BinAxis::kDistance, 0.5), io::DatasetError);
  EXPECT_NO_THROW(tools::evaluate(dataset, f.result.string())) << "plain scoring needs no truth.csv";
}

TEST(SuiteModes, RowsListOverrideSetsInlineOrByNameAndBadOnesAreRefused) {
  const fs::path path = fs::path(::testing::TempDir()) / "glassfuse_suite_modes.yaml";
  std::ofstream(path) << "mode_sets:\n  pair: [{sonar.enabled: false}, {}]\n"
                         "rows:\n"
                         "  - {id: a, label: A, scenario: x.yaml, modes: pair, bins: yaw}\n"
                         "  - {id: b, label: B, scenario: x.yaml, set: {sonar.enabled: true},\n"
                         "     modes: [{circularity.threshold: 0.4, sonar.enabled: false}], bins: distance, bin_width: 0.25}\n";
  const auto rows = tools::load_suite(path.string());
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(rows[0].modes.size(), 2u);
  EXPECT_EQ(rows[0].modes[0].name, "sonar.enabled=false");
  EXPECT_EQ(rows[0].modes[1].name, "as is");
  EXPECT_TRUE(rows[0].modes[1].overrides.empty());
  EXPECT_EQ(rows[0].bins, "yaw");
  ASSERT_EQ(rows[1].modes.size(), 1u);
  EXPECT_EQ(rows[1].modes[0].overrides.size(), 2u);
  EXPECT_EQ(rows[1].overrides.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[1].bin_width, 0.25);
  std::ofstream(path) << "rows:\n  - {id: a, label: A, scenario: x.yaml, modes: nowhere}\n";
  EXPECT_THROW(tools::load_suite(path.string()), std::runtime_error);
  std::ofstream(path) << "rows:\n  - {id: a, label: A, scenario: x.yaml, bins: speed}\n";
  EXPECT_THROW(tools::load_suite(path.string()), std::runtime_error);
  std::ofstream(path) << "rows:\n  - {id: a, label: A, scenario: x.yaml, modes: [{no.such_parameter: 1}]}\n";
  EXPECT_THROW(tools::load_suite(path.string()), std::exception);
}

}  // namespace
}  // namespace glassfuse
