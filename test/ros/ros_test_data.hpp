#pragma once
// Paths of the real ROS recordings in test/data/ros (README there) and a scratch folder per test.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace glassfuse::test {

inline std::string ros_data(const std::string& name) { return std::string(GLASSFUSE_TEST_DATA) + "/ros/" + name; }

inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("glassfuse_ros_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

// The first `keep` bytes of `from`, as a recording cut by a crash or a full disk.
inline void write_truncated(const std::string& from, const std::string& to, size_t keep) {
  const auto bytes = file_bytes(from);
  std::ofstream out(to, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(std::min(keep, bytes.size())));
}

}  // namespace glassfuse::test
