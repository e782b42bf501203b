#pragma once
// Reading recorded ROS messages from ROS 1 .bag, ROS 2 .db3 (rosbag2 sqlite3) and .mcap files,
// one interface for all three: the topics a file holds, then its messages in file order.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace glassfuse::ros {

// A bag that cannot be read; the message names the file and, where known, the byte offset.
class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How a message's bytes are laid out.
enum class Serialization { ros1, cdr };

struct TopicInfo {
  std::string name;
  std::string type;   // ROS 2 spelling: "sensor_msgs/msg/Image" (ROS 1's "sensor_msgs/Image" is rewritten)
  Serialization serialization = Serialization::cdr;
  uint64_t message_count = 0;  // 0 when the file does not say (a ROS 1 bag without index, an MCAP without summary)
};

struct BagMessage {
  const TopicInfo* topic = nullptr;  // owned by the reader, valid while it lives
  int64_t log_time_ns = 0;           // when the recorder received it ("bag time")
  std::vector<uint8_t> data;         // the serialized message (CDR with its 4-byte encapsulation header)
};

class BagReader {
 public:
  virtual ~BagReader() = default;
  virtual std::string path() const = 0;
  virtual std::string format() const = 0;  // "ROS 1 bag", "rosbag2 sqlite3", "MCAP"
  // Every topic in the file. Read from the file's index where it has one, else by scanning.
  virtual const std::vector<TopicInfo>& topics() = 0;
  // The next message, in file order; false at the end. Throws BagError on a damaged file.
  virtual bool next(BagMessage& message) = 0;
  // Why listing the topics stopped early (a cut or corrupt file), or empty: topics() then holds
  // those declared before the damage.
  const std::string& damage() const { return damage_; }
  // How far next() has got, 0..1 (for a progress bar).
  virtual double progress() const = 0;

 protected:
  std::string damage_;
};

// Opens by content: "#ROSBAG V2.0" is ROS 1, the MCAP magic is MCAP, "SQLite format 3" is rosbag2.
// A rosbag2 folder (metadata.yaml beside one .db3 or .mcap) opens its one storage file.
std::unique_ptr<BagReader> open_bag(const std::string& path);

std::unique_ptr<BagReader> open_ros1_bag(const std::string& path);
std::unique_ptr<BagReader> open_rosbag2_sqlite(const std::string& path);
std::unique_ptr<BagReader> open_mcap(const std::string& path);

// "sensor_msgs/Image" -> "sensor_msgs/msg/Image"; ROS 2 names pass unchanged.
std::string ros2_type_name(const std::string& type);

}  // namespace glassfuse::ros
