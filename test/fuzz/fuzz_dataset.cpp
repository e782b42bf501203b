// libFuzzer: a dataset folder from outside bytes. The input is split at "\n====\n" into
// dataset.yaml, frames.csv, sonar.csv and depth/000000.png; Dataset::open and every image load must
// refuse or accept, never crash, hang or allocate without bound.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "glassfuse/io/dataset.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fs::path dir = fs::temp_directory_path() / ("glassfuse_fuzz_dataset_" + std::to_string(::getpid()));
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  size_t at = 0;
  while (parts.size() < 3) {
    const size_t next = input.find("\n====\n", at);
    if (next == std::string::npos) break;
    parts.push_back(input.substr(at, next - at));
    at = next + 6;
  }
  parts.push_back(input.substr(at));
  fs::remove_all(dir);
  fs::create_directories(dir / "depth");
  const char* names[] = {"dataset.yaml", "frames.csv", "sonar.csv", "depth/000000.png"};
  for (size_t i = 0; i < parts.size(); ++i) std::ofstream(dir / names[i], std::ios::binary) << parts[i];
  try {
    const auto dataset = glassfuse::io::Dataset::open(dir.string());
    for (size_t i = 0; i < dataset.frames().size() && i < 4; ++i) {
      dataset.load_depth(i);
      dataset.load_gt_mask(i);
      dataset.load_gt_depth_mm(i);
    }
    for (const auto& row : dataset.sonar()) dataset.sonar_reading(row);
  } catch (const glassfuse::io::DatasetError&) {
    // a refusal with a message is the expected outcome for bad input
  }
  try {
    glassfuse::io::read_result(dir.string());
  } catch (const glassfuse::io::DatasetError&) {
  }
  return 0;
}
