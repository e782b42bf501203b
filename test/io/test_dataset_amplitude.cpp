// The dataset's optional amplitude column (docs/dataset.md): written, read back pixel for pixel, fed
// to the pipeline by the offline feed, and refused (file and line named) when a PNG is missing, of
// another size or bit depth.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/tools/dataset_feed.hpp"

namespace glassfuse::io {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

DatasetInfo camera() {
  DatasetInfo info;
  info.width = 64;
  info.height = 48;
  info.intrinsics = {50, 50, 31.5, 23.5};
  return info;
}

cv::Mat amplitude_of_frame(int i) {
  cv::Mat a(48, 64, CV_16UC1, cv::Scalar(300 + i));
  a.at<uint16_t>(10, 20) = 65535;  // a saturated pixel keeps its value
  a.at<uint16_t>(0, 0) = static_cast<uint16_t>(0x0102 + i);
  return a;
}

class AmplitudeColumn : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("glassfuse_amplitude_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    DatasetWriter writer(dir_.string(), camera());
    const cv::Mat depth(48, 64, CV_16UC1, cv::Scalar(1500)), mask(48, 64, CV_8UC1, cv::Scalar(0));
    writer.add_frame(0, 1000, depth, mask, cv::Mat(), amplitude_of_frame(0));
    writer.add_frame(1, 2000, depth, mask, cv::Mat());  // a frame without: its field stays empty
    writer.add_frame(2, 3000, depth, mask, cv::Mat(), amplitude_of_frame(2));
    writer.close();
  }
  std::string refusal() {
    try {
      const Dataset d = Dataset::open(dir_.string());
      for (size_t i = 0; i < d.frames().size(); ++i) d.load_amplitude(i);
    } catch (const DatasetError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(AmplitudeColumn, WhatTheWriterWroteIsReadBackPixelForPixel) {
  const std::string csv = read_text(dir_ / "frames.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "index,stamp_ns,depth,gt_mask,gt_depth,amplitude");
  EXPECT_NE(csv.find("\n0,1000,depth/000000.png,gt/000000.png,,amplitude/000000.png\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,2000,depth/000001.png,gt/000001.png,,\n"), std::string::npos) << csv;
  const Dataset d = Dataset::open(dir_.string());
  ASSERT_EQ(d.frames().size(), 3u);
  EXPECT_EQ(d.frames()[0].amplitude, "amplitude/000000.png");
  EXPECT_EQ(d.frames()[1].amplitude, "");
  for (int i : {0, 2}) {
    const cv::Mat a = d.load_amplitude(static_cast<size_t>(i));
    ASSERT_EQ(a.type(), CV_16UC1);
    EXPECT_EQ(cv::countNonZero(a != amplitude_of_frame(i)), 0) << "frame " << i;
  }
  EXPECT_TRUE(d.load_amplitude(1).empty());
  // The offline feed (process, calibrate-speckle) hands it to the pipeline with the depth.
  tools::DatasetFeed feed(d);
  EXPECT_EQ(cv::countNonZero(feed.frame(0).amplitude != amplitude_of_frame(0)), 0);
  EXPECT_TRUE(feed.frame(1).amplitude.empty());
  EXPECT_EQ(feed.frame(2).amplitude.at<uint16_t>(10, 20), 65535);
}

TEST_F(AmplitudeColumn, ADatasetWithoutAmplitudeHasNoColumnAndNoFolder) {
  const fs::path plain = dir_.string() + "_plain";
  fs::remove_all(plain);
  DatasetWriter writer(plain.string(), camera());
  writer.add_frame(0, 1000, cv::Mat(48, 64, CV_16UC1, cv::Scalar(1500)), cv::Mat(), cv::Mat());
  writer.close();
  const std::string csv = read_text(plain / "frames.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "index,stamp_ns,depth,gt_mask,gt_depth");
  EXPECT_FALSE(fs::exists(plain / "amplitude"));
  EXPECT_TRUE(Dataset::open(plain.string()).load_amplitude(0).empty());
}

TEST_F(AmplitudeColumn, TheWriterRefusesAnAmplitudeUnlikeTheDepth) {
  DatasetWriter writer((dir_.string() + "_w"), camera());
  const cv::Mat depth(48, 64, CV_16UC1, cv::Scalar(1500));
  EXPECT_THROW(writer.add_frame(0, 1000, depth, cv::Mat(), cv::Mat(), cv::Mat(24, 32, CV_16UC1)), DatasetError);
  EXPECT_THROW(writer.add_frame(0, 1000, depth, cv::Mat(), cv::Mat(), cv::Mat(48, 64, CV_8UC1)), DatasetError);
}

TEST_F(AmplitudeColumn, AnAmplitudeOfAnotherSizeIsRefusedAtOpenNamingTheFile) {
  cv::imwrite((dir_ / "amplitude" / "000002.png").string(), cv::Mat(24, 32, CV_16UC1, cv::Scalar(5)));
  const std::string why = refusal();
  EXPECT_NE(why.find("amplitude/000002.png: 32x24 does not match dataset.yaml camera 64x48"), std::string::npos) << why;
}

TEST_F(AmplitudeColumn, An8BitAmplitudeIsRefused) {
  cv::imwrite((dir_ / "amplitude" / "000000.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(5)));
  const std::string why = refusal();
  EXPECT_NE(why.find("amplitude/000000.png: amplitude must be 16-bit single-channel"), std::string::npos) << why;
}

TEST_F(AmplitudeColumn, AMissingAmplitudeFileIsRefusedWithItsLine) {
  fs::remove(dir_ / "amplitude" / "000002.png");
  const std::string why = refusal();
  EXPECT_NE(why.find("frames.csv:4: amplitude file 'amplitude/000002.png' does not exist"), std::string::npos) << why;
}

}  // namespace
}  // namespace glassfuse::io
