// eval's figure explains itself: a title over each column, a legend swatch of every colour drawn,
// the depth colour bar (0 to 4 m) and "no ground truth" on the truth panel of a frame nobody
// labelled. Checked by the pixels where each is drawn, not only that a PNG was written.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/figure_annotations.hpp"

namespace glassfuse {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 64, kH = 48;  // enlarged 5x in the figure (three panels of 320 px), then halved

// One frame: depth rising 0.5 -> 3.5 m left to right, the left half glass (found and, with
// `truth`, labelled).
fs::path make_folders(const std::string& name, bool truth) {
  const fs::path root = fs::path(::testing::TempDir()) / name;
  fs::remove_all(root);
  io::DatasetInfo info;
  info.width = kW;
  info.height = kH;
  info.intrinsics = {60, 60, 31.5, 23.5};
  io::DatasetWriter dataset((root / "dataset").string(), info);
  cv::Mat depth(kH, kW, CV_16UC1);
  for (int x = 0; x < kW; ++x) depth.col(x).setTo(500 + 3000 * x / (kW - 1));
  cv::Mat glass(kH, kW, CV_8UC1, cv::Scalar(0));
  glass(cv::Rect(0, 0, kW / 2, kH)).setTo(255);
  dataset.add_frame(0, 0, depth, truth ? glass : cv::Mat(), cv::Mat());
  dataset.close();
  io::ResultWriter result((root / "result").string());
  result.add(0, 0, depth, glass, 1, 100);
  return root;
}

bool near(const cv::Vec3b& a, const cv::Scalar& b, int tolerance = 12) {
  for (int c = 0; c < 3; ++c) {
    if (std::abs(a[c] - static_cast<int>(b[c])) > tolerance) return false;
  }
  return true;
}

int count_colour(const cv::Mat& image, const cv::Rect& area, const cv::Scalar& colour) {
  int n = 0;
  for (int y = area.y; y < area.y + area.height; ++y) {
    for (int x = area.x; x < area.x + area.width; ++x) n += near(image.at<cv::Vec3b>(y, x), colour) ? 1 : 0;
  }
  return n;
}

cv::Mat figure_of(const fs::path& root) {
  const io::Dataset dataset = io::Dataset::open((root / "dataset").string());
  const std::string png = (root / "figure.png").string();
  tools::write_figure(dataset, (root / "result").string(), png);
  return cv::imread(png, cv::IMREAD_COLOR);
}

TEST(EvalFigure, ColumnTitlesLegendAndDepthColourBarAreDrawn) {
  const cv::Mat f = figure_of(make_folders("eval_figure_truth", true));
  ASSERT_FALSE(f.empty());
  // Halved: 3 panels of 320 px -> 480 wide; 20 rows of titles, 120 of panels, 22 of legend, 30 of bar.
  ASSERT_EQ(f.cols, 480);
  ASSERT_EQ(f.rows, 20 + 120 + 22 + 30);
  const cv::Scalar white(255, 255, 255), truth(255, 200, 0);
  // A title over each column: white text on the grey band.
  for (int c = 0; c < 3; ++c) EXPECT_GT(count_colour(f, {c * 160, 0, 160, 20}, white), 20) << "column " << c;
  // The legend band (between the panels and the bar): the ground-truth swatch in its colour, the
  // speckle outline's white ring, the labels.
  const cv::Rect legend(0, 140, 480, 22);
  EXPECT_GT(count_colour(f, legend, truth), 16) << "ground-truth swatch";
  EXPECT_GT(count_colour(f, legend, white), 60) << "white ring and labels";
  // The colour bar: TURBO from 0 m at its left to 4 m at its right, many colours in between.
  const int bar_row = f.rows - 30 + (tools::kColourBarTop + tools::kColourBarHeight / 2) / 2;
  const int left = tools::kColourBarLeft / 2 + 1, right = (tools::kColourBarLeft + tools::kColourBarWidth) / 2 - 2;
  cv::Mat ends(1, 2, CV_8UC1), turbo;
  ends.at<uint8_t>(0, 0) = 0;
  ends.at<uint8_t>(0, 1) = 255;
  cv::applyColorMap(ends, turbo, cv::COLORMAP_TURBO);
  const cv::Vec3b zero = turbo.at<cv::Vec3b>(0, 0), four = turbo.at<cv::Vec3b>(0, 1);
  EXPECT_TRUE(near(f.at<cv::Vec3b>(bar_row, left), cv::Scalar(zero[0], zero[1], zero[2]), 30)) << f.at<cv::Vec3b>(bar_row, left);
  EXPECT_TRUE(near(f.at<cv::Vec3b>(bar_row, right), cv::Scalar(four[0], four[1], four[2]), 30)) << f.at<cv::Vec3b>(bar_row, right);
  std::set<int> colours;
  for (int x = left; x <= right; ++x) {
    const cv::Vec3b p = f.at<cv::Vec3b>(bar_row, x);
    colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
  }
  EXPECT_GT(colours.size(), 100u) << "a gradient, not a swatch";
  // Tick labels in metres under the bar.
  EXPECT_GT(count_colour(f, {left - 4, f.rows - 10, right - left + 8, 10}, white), 20);
  // The truth panel shows the labelled glass.
  EXPECT_GT(count_colour(f, {320, 20, 160, 120}, truth), 3000);
}

TEST(EvalFigure, ATruthPanelWithoutLabelsSaysNoGroundTruth) {
  const cv::Mat f = figure_of(make_folders("eval_figure_no_truth", false));
  ASSERT_FALSE(f.empty());
  // The third panel was plain black; now it says why, in white, about its middle.
  EXPECT_GT(count_colour(f, {320, 60, 160, 40}, cv::Scalar(255, 255, 255)), 50);
  EXPECT_EQ(count_colour(f, {320, 20, 160, 120}, cv::Scalar(255, 200, 0)), 0);
}

}  // namespace
}  // namespace glassfuse
