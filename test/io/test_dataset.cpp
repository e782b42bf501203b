// Dataset folders: what the readers accept, and how they refuse malformed ones (file and line named).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "glassfuse/io/dataset.hpp"

namespace glassfuse::io {
namespace {

namespace fs = std::filesystem;

class DatasetFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("glassfuse_dataset_" + std::string(
        ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    DatasetInfo info;
    info.width = 64;
    info.height = 48;
    info.intrinsics = {50, 50, 31.5, 23.5};
    DatasetWriter writer(dir_.string(), info);
    cv::Mat depth(48, 64, CV_16UC1, cv::Scalar(1500));
    cv::Mat mask(48, 64, CV_8UC1, cv::Scalar(0));
    writer.add_frame(0, 1000, depth, mask, depth);
    writer.add_frame(1, 2000, depth, mask, depth);
    writer.add_sonar(900, 1.5);
    writer.add_sonar(1900, 1.52);
    writer.close();
  }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::string refusal() {
    try {
      const Dataset d = Dataset::open(dir_.string());
      d.load_depth(0);
      d.load_depth(1);
    } catch (const DatasetError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(DatasetFolder, ReadsWhatTheWriterWrote) {
  const Dataset d = Dataset::open(dir_.string());
  EXPECT_EQ(d.info().width, 64);
  EXPECT_DOUBLE_EQ(d.info().intrinsics.fx, 50);
  ASSERT_EQ(d.frames().size(), 2u);
  EXPECT_EQ(d.frames()[1].stamp_ns, 2000);
  ASSERT_EQ(d.sonar().size(), 2u);
  EXPECT_DOUBLE_EQ(d.sonar()[1].range_m, 1.52);
  const cv::Mat depth = d.load_depth(1);
  EXPECT_EQ(depth.type(), CV_16UC1);
  EXPECT_EQ(depth.at<uint16_t>(10, 10), 1500);
}

TEST_F(DatasetFolder, ExtraColumnsAreIgnored) {
  write("sonar.csv", "stamp_ns,range_m,temperature\n900,1.5,21\n");
  const Dataset d = Dataset::open(dir_.string());
  ASSERT_EQ(d.sonar().size(), 1u);
  EXPECT_DOUBLE_EQ(d.sonar()[0].range_m, 1.5);
}

TEST_F(DatasetFolder, MissingMetadataIsNamed) {
  fs::remove(dir_ / "dataset.yaml");
  EXPECT_NE(refusal().find("dataset.yaml: missing"), std::string::npos) << refusal();
}

TEST_F(DatasetFolder, WrongFormatIsRefused) {
  write("dataset.yaml", "format: something-else\nversion: 1\n");
  EXPECT_NE(refusal().find("format is not 'glassfuse-dataset'"), std::string::npos) << refusal();
}

TEST_F(DatasetFolder, BadHeaderNamesFileAndLine) {
  write("frames.csv", "idx,stamp,depth,gt_mask\n0,1000,depth/000000.png,\n");
  const std::string why = refusal();
  EXPECT_NE(why.find("frames.csv:1: bad header"), std::string::npos) << why;
}

TEST_F(DatasetFolder, NonNumericFieldNamesFileAndLine) {
  write("sonar.csv", "stamp_ns,range_m\n900,1.5\n1900,far\n");
  const std::string why = refusal();
  EXPECT_NE(why.find("sonar.csv:3"), std::string::npos) << why;
  EXPECT_NE(why.find("range_m"), std::string::npos) << why;
}

TEST_F(DatasetFolder, MissingImageIsNamed) {
  fs::remove(dir_ / "depth" / "000001.png");
  EXPECT_NE(refusal().find("000001.png"), std::string::npos) << refusal();
}

TEST_F(DatasetFolder, ImageOfTheWrongSizeIsRefused) {
  cv::imwrite((dir_ / "depth" / "000001.png").string(), cv::Mat(10, 10, CV_16UC1, cv::Scalar(1)));
  const std::string why = refusal();
  EXPECT_NE(why.find("10x10"), std::string::npos) << why;
}

TEST_F(DatasetFolder, EightBitDepthIsRefused) {
  cv::imwrite((dir_ / "depth" / "000000.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(1)));
  EXPECT_NE(refusal().find("must be 16-bit"), std::string::npos) << refusal();
}

}  // namespace
}  // namespace glassfuse::io
