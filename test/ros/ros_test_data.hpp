#pragma once
// Paths of the real ROS recordings in test/data/ros (README there), a scratch folder per test, and
// the independent MCAP checker (tools/mcap-check, run by node).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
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

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Runs a shell command; appends its stdout and stderr to `out`; its exit status (-1 if it did not start).
inline int run_command(const std::string& command, std::string& out) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[65536];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs mcap-check.mjs; its stdout, or skips the test when node or the npm packages are missing.
inline bool run_mcap_check(const std::string& args, std::string& out) {
  namespace fs = std::filesystem;
  const fs::path script = GLASSFUSE_MCAP_CHECK;
  if (!fs::exists(script.parent_path() / "node_modules" / "@mcap" / "core")) return false;
  const int status = run_command("node '" + script.string() + "' " + args, out);
  EXPECT_EQ(status, 0) << out;
  return true;
}

}  // namespace glassfuse::test

#define REQUIRE_MCAP_CHECK(args, out)                                                                            \
  if (!glassfuse::test::run_mcap_check(args, out)) GTEST_SKIP() << "node or tools/mcap-check/node_modules missing: run scripts/install-deps"

