#include "glassfuse/ros/bag_reader.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

namespace glassfuse::ros {

namespace fs = std::filesystem;

std::string ros2_type_name(const std::string& type) {
  const size_t slash = type.find('/');
  if (slash == std::string::npos || type.find('/', slash + 1) != std::string::npos) return type;
  return type.substr(0, slash) + "/msg/" + type.substr(slash + 1);
}

namespace {

// A rosbag2 folder holds metadata.yaml and its storage files; we read a folder of exactly one.
std::string storage_file(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const auto ext = entry.path().extension();
    if (ext == ".db3" || ext == ".mcap") files.push_back(entry.path().string());
  }
  if (files.empty()) throw BagError(dir + ": a folder without a .db3 or .mcap file");
  if (files.size() > 1) throw BagError(dir + ": holds " + std::to_string(files.size()) + " storage files (a split bag); pass one file");
  return files.front();
}

}  // namespace

std::unique_ptr<BagReader> open_bag(const std::string& given) {
  if (!fs::exists(given)) throw BagError(given + ": does not exist");
  const std::string path = fs::is_directory(given) ? storage_file(given) : given;
  // A FIFO would block the open below for ever (import of a FIFO hung); a device never ends.
  if (!fs::is_regular_file(path)) throw BagError(path + ": not a regular file (a FIFO, device or socket is not a recording)");
  char head[16] = {};
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BagError(path + ": cannot open");
  in.read(head, sizeof(head));
  const auto got = static_cast<size_t>(in.gcount());
  if (got >= 13 && std::memcmp(head, "#ROSBAG V2.0\n", 13) == 0) return open_ros1_bag(path);
  if (got >= 8 && std::memcmp(head, "\x89MCAP0\r\n", 8) == 0) return open_mcap(path);
  if (got >= 16 && std::memcmp(head, "SQLite format 3", 16) == 0) return open_rosbag2_sqlite(path);
  if (got >= 9 && std::memcmp(head, "#ROSBAG V", 9) == 0) throw BagError(path + ": a ROS 1 bag of a version other than 2.0");
  throw BagError(path + ": neither a ROS 1 bag, an MCAP file nor a rosbag2 sqlite3 database");
}

}  // namespace glassfuse::ros
