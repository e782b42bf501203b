#pragma once
// An empty folder of the test's own under the test temp dir (removed first if a run left it).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace glassfuse::test {

inline std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("glassfuse_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace glassfuse::test
