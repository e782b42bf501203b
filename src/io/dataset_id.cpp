#include "glassfuse/io/dataset_id.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "glassfuse/io/atomic_file.hpp"
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/echoed.hpp"
#include "glassfuse/io/safe_paths.hpp"
#include "glassfuse/io/yaml_limits.hpp"

namespace glassfuse::io {

namespace fs = std::filesystem;

namespace {

class Fnv1a {
 public:
  void add(const char* data, size_t size) {
    for (size_t i = 0; i < size; ++i) {
      hash_ ^= static_cast<unsigned char>(data[i]);
      hash_ *= 0x100000001b3ULL;
    }
  }
  // A file's bytes, then its length, so moving bytes between two files changes the id.
  void add_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw DatasetError(path + ": cannot read for the dataset id");
    char buffer[1 << 16];
    uint64_t total = 0;
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
      add(buffer, static_cast<size_t>(in.gcount()));
      total += static_cast<uint64_t>(in.gcount());
    }
    add(reinterpret_cast<const char*>(&total), sizeof total);
  }
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace

std::string dataset_id(const Dataset& dataset) {
  Fnv1a h;
  h.add_file(confined_path(dataset.dir(), "dataset.yaml"));
  h.add_file(confined_path(dataset.dir(), "frames.csv"));
  for (const auto& frame : dataset.frames()) h.add_file(confined_path(dataset.dir(), frame.depth));
  return h.hex();
}

void write_dataset_id(const std::string& result_dir, const std::string& id) {
  write_file_atomically((fs::path(result_dir) / kDatasetIdFile).string(), id + "\n");
}

std::string read_dataset_id(const std::string& result_dir) {
  const fs::path path = fs::path(result_dir) / kDatasetIdFile;
  if (!fs::exists(fs::symlink_status(path))) return "";
  std::string text;
  try {
    text = read_regular_file(confined_path(result_dir, kDatasetIdFile), 4096);
  } catch (const std::runtime_error& e) {
    throw DatasetError(path.string() + ": " + e.what());
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (text.size() != 16 || text.find_first_not_of("0123456789abcdef") != std::string::npos) {
    throw DatasetError(path.string() + ": '" + echoed(text) + "' is not a dataset id (16 hex digits)");
  }
  return text;
}

bool check_result_pair(const Dataset& dataset, const std::string& result_dir, bool force) {
  const std::string named = read_dataset_id(result_dir);
  if (named.empty()) return false;
  const std::string actual = dataset_id(dataset);
  if (named != actual && !force) {
    throw DatasetError(result_dir + " was made from dataset " + named + ", not from " + dataset.dir() + " (" + actual +
                       "); pass --force-pair to use it anyway");
  }
  return true;
}

}  // namespace glassfuse::io
