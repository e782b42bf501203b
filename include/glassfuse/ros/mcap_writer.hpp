#pragma once
// An MCAP writer (mcap.dev/spec): chunked (none, zstd or lz4) with message indexes, a summary
// (schemas, channels, statistics, chunk indexes) and summary offsets, so readers can seek. Written to
// FILE.part and renamed onto FILE by close(): a file at FILE is always complete.
#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace glassfuse::ros {

enum class McapCompression { none, zstd, lz4 };
McapCompression parse_mcap_compression(const std::string& name);  // "none", "zstd", "lz4"

// Whether `path` is an MCAP file McapWriter wrote (its header record names library "glassfuse"):
// what --overwrite may replace (io::OwnedFile).
bool written_by_glassfuse(const std::string& path);

class McapWriter {
 public:
  explicit McapWriter(const std::string& path, McapCompression compression = McapCompression::zstd,
                      size_t chunk_bytes = 4u << 20);
  ~McapWriter();  // closes if close() was not called (errors then are lost: call close())
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // A ROS 2 channel: the schema is the type's ros2msg definition (with its dependencies), messages
  // are CDR. `type` is "sensor_msgs/msg/Image" and the like; see ros2_definitions.hpp.
  uint16_t add_ros2_channel(const std::string& topic, const std::string& type);
  void write(uint16_t channel, uint64_t log_time_ns, uint64_t publish_time_ns, const std::vector<uint8_t>& data);
  // The same on the channel of `topic` and `type`, added with its first message: a writer that only
  // writes this way declares no channel without messages (a flight without sonar has no Range channel).
  void write(const std::string& topic, const std::string& type, uint64_t log_time_ns, uint64_t publish_time_ns,
             const std::vector<uint8_t>& data);
  void close();

  uint64_t messages() const { return message_count_; }
  const std::string& path() const { return path_; }

 private:
  struct ChunkIndex {
    uint64_t start_time, end_time, offset, length, index_length, compressed_size, uncompressed_size;
    std::map<uint16_t, uint64_t> index_offsets;
  };
  void put(const void* data, size_t n);
  void put_record(uint8_t op, const std::vector<uint8_t>& body);
  void flush_chunk();

  std::string path_, part_path_;
  std::ofstream out_;
  McapCompression compression_;
  size_t chunk_bytes_;
  uint64_t offset_ = 0;
  uint32_t crc_ = 0;
  bool closed_ = false;

  std::map<std::string, uint16_t> schema_ids_;
  std::map<std::pair<std::string, std::string>, uint16_t> channel_ids_;  // (topic, type) of write(topic, type, ...)
  std::vector<std::vector<uint8_t>> schema_records_, channel_records_;
  std::vector<uint64_t> channel_counts_;

  std::vector<uint8_t> chunk_;  // uncompressed records of the open chunk
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;  // channel -> (time, offset)
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<ChunkIndex> chunks_;

  uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
  std::vector<uint32_t> sequence_;
};

}  // namespace glassfuse::ros
