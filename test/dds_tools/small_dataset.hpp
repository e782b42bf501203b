#pragma once
// A tiny dataset (32x24) for the replay and record tests: frame i has stamp stamps[i] and a ground
// truth mask that is all glass on even frames, none on odd ones.
#include <filesystem>
#include <string>
#include <vector>

#include "glassfuse/io/dataset.hpp"

namespace glassfuse::test {

constexpr int kSmallWidth = 32, kSmallHeight = 24;

inline std::string make_small_dataset(const std::filesystem::path& dir, const std::vector<int64_t>& stamps) {
  std::filesystem::remove_all(dir);
  io::DatasetInfo info;
  info.width = kSmallWidth;
  info.height = kSmallHeight;
  info.intrinsics = {30, 30, 15.5, 11.5};
  io::DatasetWriter writer(dir.string(), info);
  const cv::Mat depth(kSmallHeight, kSmallWidth, CV_16UC1, cv::Scalar(1500));
  for (size_t i = 0; i < stamps.size(); ++i) {
    const cv::Mat truth(kSmallHeight, kSmallWidth, CV_8UC1, cv::Scalar(i % 2 == 0 ? 255 : 0));
    writer.add_frame(static_cast<int64_t>(i), stamps[i], depth, truth, cv::Mat());
  }
  writer.close();
  return dir.string();
}

}  // namespace glassfuse::test
