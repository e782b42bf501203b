// ROS 1 bag format 2.0 (wiki.ros.org/Bags/Format/2.0), read by us: Debian's librosbag-storage-dev
// pulls 69 packages (Boost, console-bridge, roscpp serialization) for what is ~200 lines of record
// parsing. Records are <header_len><header fields name=value><data_len><data>; messages live in
// chunks (none, lz4 or bz2 compressed) next to the connection records that name their topics.
#include <algorithm>
#include <deque>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <memory>
#include <system_error>
#include <thread>
#include <utility>

#include "byte_cursor.hpp"
#include "chunk_decompress.hpp"
#include "glassfuse/io/echoed.hpp"
#include "glassfuse/ros/bag_reader.hpp"

namespace glassfuse::ros {

namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr uint8_t kOpMessageData = 0x02, kOpBagHeader = 0x03, kOpIndexData = 0x04, kOpChunk = 0x05, kOpConnection = 0x07;

using Fields = std::map<std::string, std::string>;

Fields parse_fields(const uint8_t* data, size_t size) {
  Fields fields;
  ByteCursor c(data, size);
  while (!c.done()) {
    const uint32_t n = c.read<uint32_t>();
    const uint8_t* p = c.take(n, "header field");
    const std::string field(reinterpret_cast<const char*>(p), n);
    const size_t eq = field.find('=');
    if (eq == std::string::npos) throw ShortRead("header field without '='");
    fields[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return fields;
}

template <class T>
T field_value(const Fields& fields, const std::string& name) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != sizeof(T)) throw ShortRead("record has no " + name + " field");
  T v;
  std::memcpy(&v, it->second.data(), sizeof(T));
  return v;
}

// Stated bytes of the chunks decompressing ahead at once (at least one chunk always is): with the
// chunk being read, at most this plus two chunks at once (docs/ros.md's peak memory).
constexpr uint64_t kMaxBytesAhead = uint64_t{64} << 20;

// A chunk's records, uncompressed. Pure (no reader state), so chunks ahead decompress on other threads.
std::vector<uint8_t> chunk_records(const Fields& fields, std::vector<uint8_t>& data) {
  const std::string compression = fields.count("compression") ? fields.at("compression") : "";
  const uint32_t size = field_value<uint32_t>(fields, "size");
  ChunkCodec codec = ChunkCodec::none;
  if (compression == "lz4") codec = ChunkCodec::lz4;
  else if (compression == "bz2") codec = ChunkCodec::bz2;
  else if (compression != "none") throw ShortRead("unknown chunk compression '" + io::echoed(compression) + "'");
  if (codec == ChunkCodec::none && size == data.size() && size <= kMaxChunkBytes) return std::move(data);
  return decompress_chunk(codec, data.data(), data.size(), size);
}

// bz2 decompresses at ~30 MB/s: a VGA flight's chunks took 1.7 s of a 3 s import on one thread.
// Up to this many chunks ahead of the one being read are decompressed in parallel.
size_t chunks_ahead() {
  static const size_t n = std::clamp<size_t>(std::thread::hardware_concurrency(), 2, 8);
  return n;
}

class Ros1BagReader : public BagReader {
 public:
  explicit Ros1BagReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw BagError(path + ": cannot open");
    file_size_ = std::filesystem::file_size(path);
    char magic[sizeof(kMagic) - 1];
    if (!in_.read(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(magic)) != 0) {
      throw BagError(path + ": not a ROS 1 bag (no '#ROSBAG V2.0' line)");
    }
    Record header;
    if (!read_record(header) || header.op != kOpBagHeader) throw BagError(path + ": first record is not the bag header");
    index_pos_ = field_value<uint64_t>(header.fields, "index_pos");
    data_start_ = static_cast<uint64_t>(in_.tellg());
  }

  std::string path() const override { return path_; }
  std::string format() const override { return "ROS 1 bag"; }

  const std::vector<TopicInfo>& topics() override {
    if (topics_ready_) return topics_;
    // The connection records after index_pos list every topic without reading the chunks. A bag
    // whose recording was cut (index_pos 0 or past the end) has none: scan the file instead.
    if (index_pos_ > data_start_ && index_pos_ < file_size_) {
      in_.seekg(static_cast<std::streamoff>(index_pos_));
      Record r;
      while (read_record(r)) {
        if (r.op == kOpConnection) add_connection(r);
      }
    } else {
      in_.seekg(static_cast<std::streamoff>(data_start_));
      Record r;
      try {
        while (read_record(r)) {
          if (r.op == kOpConnection) add_connection(r);
          if (r.op == kOpChunk) {
            for_each_in_chunk(r, [&](Record& inner) {
              if (inner.op == kOpConnection) add_connection(inner);
            });
          }
        }
      } catch (const BagError& e) {
        damage_ = e.what();
        // A cut file: the topics seen so far; next() meets the damage again and names the message.
      }
    }
    topics_ready_ = true;
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(data_start_));
    return topics_;
  }

  bool next(BagMessage& message) override {
    topics();
    while (true) {
      if (pending_pos_ < pending_.size()) {
        Message& m = pending_[pending_pos_++];
        message.topic = &topics_.at(connection_topic_.at(m.conn));
        message.log_time_ns = m.time_ns;
        message.data = std::move(m.data);
        return true;
      }
      pending_.clear();
      pending_pos_ = 0;
      // A chunk damaged part-way is reported once the messages before the damage are delivered.
      if (damage_after_pending_) std::rethrow_exception(std::exchange(damage_after_pending_, nullptr));
      read_ahead();
      if (ahead_.empty()) return false;
      Ahead next = std::move(ahead_.front());
      ahead_.pop_front();
      delivered_offset_ = next.record.offset;
      if (next.damage) std::rethrow_exception(next.damage);
      try {
        if (next.record.op == kOpChunk) {
          --chunks_ahead_;
          bytes_ahead_ -= next.stated_bytes;
          std::vector<uint8_t> raw;
          try {
            raw = next.records.get();
          } catch (const ShortRead& e) {
            throw corrupt_chunk(next.record.offset, e);
          }
          for_each_record(raw, next.record.offset, [&](Record& inner) { take_message(inner); });
        } else {
          take_message(next.record);
        }
      } catch (const BagError&) {
        if (pending_.empty()) throw;
        damage_after_pending_ = std::current_exception();
      }
    }
  }

  // How far the delivered messages are into the file (the reader itself runs a few chunks ahead).
  double progress() const override {
    if (finished_ && ahead_.empty() && pending_pos_ >= pending_.size()) return 1.0;
    return static_cast<double>(delivered_offset_) / static_cast<double>(file_size_);
  }

 private:
  struct Record {
    uint8_t op = 0;
    Fields fields;
    std::vector<uint8_t> data;
    uint64_t offset = 0;
  };
  struct Message {
    uint32_t conn;
    int64_t time_ns;
    std::vector<uint8_t> data;
  };
  // A record read ahead; a chunk's records are being decompressed on another thread.
  struct Ahead {
    Record record;
    std::future<std::vector<uint8_t>> records;  // chunks only; the task owns its input
    uint64_t stated_bytes = 0;                  // chunks only: the uncompressed size it states
    std::exception_ptr damage;                  // the record could not be read
  };

  // Keeps chunks_ahead() chunks read and decompressing, with the records between them, in file
  // order. A damaged record is thrown when the reader reaches it, after every message before it.
  void read_ahead() {
    // The second bound: a bag with messages outside chunks must not be read whole into memory.
    while (!finished_ && chunks_ahead_ < chunks_ahead() && ahead_.size() < 4 * chunks_ahead() &&
           (chunks_ahead_ == 0 || bytes_ahead_ < kMaxBytesAhead)) {
      Ahead a;
      try {
        if ((index_pos_ > data_start_ && static_cast<uint64_t>(in_.tellg()) >= index_pos_) || !read_record(a.record)) {
          finished_ = true;  // the index section follows the last chunk: no messages there
          return;
        }
      } catch (const BagError&) {
        a.damage = std::current_exception();
        finished_ = true;
        ahead_.push_back(std::move(a));
        return;
      }
      // Each chunk is followed by an index record per connection: nothing to read there, and queued
      // they would count against the chunks ahead (one chunk in flight, not two: measured).
      if (a.record.op == kOpIndexData) continue;
      if (a.record.op == kOpChunk) {
        const auto size = a.record.fields.find("size");  // checked when decompressed
        if (size != a.record.fields.end() && size->second.size() == sizeof(uint32_t)) {
          a.stated_bytes = field_value<uint32_t>(a.record.fields, "size");
        }
        ++chunks_ahead_;
        bytes_ahead_ += a.stated_bytes;
        // Shared, so the task is cheap to copy: a failed std::async may have consumed what it was given.
        auto input = std::make_shared<std::pair<Fields, std::vector<uint8_t>>>(a.record.fields, std::move(a.record.data));
        auto task = [input] { return chunk_records(input->first, input->second); };
        try {
          a.records = std::async(std::launch::async, task);
        } catch (const std::system_error&) {
          a.records = std::async(std::launch::deferred, task);  // no thread to be had: decompressed when reached
        }
      }
      ahead_.push_back(std::move(a));
    }
  }

  // One record from the file; false at a clean end. A record cut short is a BagError.
  bool read_record(Record& r) {
    r.offset = static_cast<uint64_t>(in_.tellg());
    if (r.offset >= file_size_) return false;
    try {
      std::vector<uint8_t> header = read_block("record header");
      r.fields = parse_fields(header.data(), header.size());
      r.op = field_value<uint8_t>(r.fields, "op");
      r.data = read_block("record data");
    } catch (const ShortRead& e) {
      throw BagError(path_ + ": truncated or corrupt record at byte " + std::to_string(r.offset) + " (" + e.what() + ")");
    }
    return true;
  }

  std::vector<uint8_t> read_block(const char* what) {
    uint32_t n = 0;
    if (!in_.read(reinterpret_cast<char*>(&n), 4)) throw ShortRead(std::string("end of file in the length of the ") + what);
    const uint64_t here = static_cast<uint64_t>(in_.tellg());
    if (n > file_size_ - here) {
      throw ShortRead(std::string(what) + " of " + std::to_string(n) + " bytes runs past the end of the file (" +
                      std::to_string(file_size_ - here) + " left)");
    }
    std::vector<uint8_t> block(n);
    if (n > 0 && !in_.read(reinterpret_cast<char*>(block.data()), n)) throw ShortRead(std::string("cannot read ") + what);
    return block;
  }

  template <class F>
  void for_each_in_chunk(Record& chunk, F&& f) {
    std::vector<uint8_t> raw;
    try {
      raw = chunk_records(chunk.fields, chunk.data);
    } catch (const ShortRead& e) {
      throw corrupt_chunk(chunk.offset, e);
    }
    for_each_record(raw, chunk.offset, f);
  }

  template <class F>
  void for_each_record(const std::vector<uint8_t>& raw, uint64_t chunk_offset, F&& f) {
    try {
      ByteCursor c(raw.data(), raw.size());
      while (!c.done()) {
        Record inner;
        inner.offset = chunk_offset;
        const uint32_t header_len = c.read<uint32_t>();
        const uint8_t* header = c.take(header_len, "record header");
        inner.fields = parse_fields(header, header_len);
        inner.op = field_value<uint8_t>(inner.fields, "op");
        const uint32_t data_len = c.read<uint32_t>();
        const uint8_t* data = c.take(data_len, "record data");
        inner.data.assign(data, data + data_len);
        f(inner);
      }
    } catch (const ShortRead& e) {
      throw corrupt_chunk(chunk_offset, e);
    }
  }

  BagError corrupt_chunk(uint64_t offset, const ShortRead& e) const {
    return BagError(path_ + ": corrupt chunk at byte " + std::to_string(offset) + " (" + e.what() + ")");
  }

  void add_connection(const Record& r) {
    const uint32_t conn = field_value<uint32_t>(r.fields, "conn");
    if (connection_topic_.count(conn)) return;
    const Fields info = parse_fields(r.data.data(), r.data.size());
    const std::string topic = r.fields.count("topic") ? r.fields.at("topic") : "";
    const std::string type = ros2_type_name(info.count("type") ? info.at("type") : "");
    for (size_t i = 0; i < topics_.size(); ++i) {
      if (topics_[i].name == topic && topics_[i].type == type) {
        connection_topic_[conn] = i;  // one topic, several publishers
        return;
      }
    }
    connection_topic_[conn] = topics_.size();
    topics_.push_back({topic, type, Serialization::ros1, 0});
  }

  void take_message(Record& r) {
    if (r.op == kOpConnection) {
      add_connection(r);  // a scan from the start meets connections before their messages
      return;
    }
    if (r.op != kOpMessageData) return;
    const uint32_t conn = field_value<uint32_t>(r.fields, "conn");
    const uint64_t time = field_value<uint64_t>(r.fields, "time");  // sec u32, nsec u32
    if (!connection_topic_.count(conn)) {
      throw BagError(path_ + ": message at byte " + std::to_string(r.offset) + " names connection " +
                     std::to_string(conn) + ", which the bag never declares");
    }
    const int64_t time_ns = static_cast<int64_t>(time & 0xffffffffu) * 1000000000LL + static_cast<int64_t>(time >> 32);
    pending_.push_back({conn, time_ns, std::move(r.data)});
  }

  std::string path_;
  std::ifstream in_;
  uint64_t file_size_ = 0, index_pos_ = 0, data_start_ = 0;
  bool topics_ready_ = false, finished_ = false;
  std::vector<TopicInfo> topics_;
  std::map<uint32_t, size_t> connection_topic_;
  std::vector<Message> pending_;
  size_t pending_pos_ = 0;
  std::deque<Ahead> ahead_;
  size_t chunks_ahead_ = 0;   // chunks in ahead_
  uint64_t bytes_ahead_ = 0;  // the uncompressed bytes they state
  uint64_t delivered_offset_ = 0;
  std::exception_ptr damage_after_pending_;
};

}  // namespace

std::unique_ptr<BagReader> open_ros1_bag(const std::string& path) { return std::make_unique<Ros1BagReader>(path); }

}  // namespace glassfuse::ros
