// MCAP (mcap.dev/spec) read by us: no Debian package reads it. A linear pass over the data section,
// decompressing chunks (none, zstd, lz4) as they come; the summary section, where present, gives
// the channels and message counts up front. Only the records a reader of messages needs are parsed.
#include <filesystem>
#include <fstream>
#include <map>

#include "byte_cursor.hpp"
#include "chunk_decompress.hpp"
#include "glassfuse/io/echoed.hpp"
#include "glassfuse/ros/bag_reader.hpp"
#include "mcap_format.hpp"

namespace glassfuse::ros {

namespace {

ChunkCodec mcap_codec(const std::string& compression) {
  if (compression.empty()) return ChunkCodec::none;
  if (compression == "zstd") return ChunkCodec::zstd;
  if (compression == "lz4") return ChunkCodec::lz4;
  throw ShortRead("unknown chunk compression '" + io::echoed(compression) + "'");
}

class McapReader : public BagReader {
 public:
  explicit McapReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw BagError(path + ": cannot open");
    file_size_ = std::filesystem::file_size(path);
    uint8_t magic[8];
    if (!in_.read(reinterpret_cast<char*>(magic), 8) || std::memcmp(magic, mcap::kMagic, 8) != 0) {
      throw BagError(path + ": not an MCAP file (bad magic)");
    }
    data_start_ = 8;
  }

  std::string path() const override { return path_; }
  std::string format() const override { return "MCAP"; }

  const std::vector<TopicInfo>& topics() override {
    if (topics_ready_) return topics_;
    topics_ready_ = true;
    if (!read_summary()) {
      // No usable summary (a file cut while recording): scan for the channels, as far as it reads.
      try {
        in_.seekg(static_cast<std::streamoff>(data_start_));
        Record r;
        while (read_record(r)) {
          if (r.op == mcap::kChunk) {
            for_each_in_chunk(r, [&](uint8_t op, ByteCursor& c) { scan_definition(op, c); });
          } else {
            outside_chunk(r, [&](ByteCursor& c) { scan_definition(r.op, c); });
          }
        }
      } catch (const BagError& e) {
        damage_ = e.what();
        // next() meets the damage again and the importer names the message it was at.
      }
    }
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(data_start_));
    return topics_;
  }

  bool next(BagMessage& message) override {
    topics();
    while (true) {
      if (pending_pos_ < pending_.size()) {
        auto& m = pending_[pending_pos_++];
        message.topic = &topics_.at(m.topic);
        message.log_time_ns = m.log_time_ns;
        message.data = std::move(m.data);
        return true;
      }
      pending_.clear();
      pending_pos_ = 0;
      if (ended_) return false;
      Record r;
      if (!read_record(r)) return false;
      if (r.op == mcap::kChunk) {
        for_each_in_chunk(r, [&](uint8_t op, ByteCursor& c) { take(op, c, r.offset); });
      } else if (r.op == mcap::kDataEnd || r.op == mcap::kFooter) {
        ended_ = true;  // the summary section follows: no more messages
      } else {
        outside_chunk(r, [&](ByteCursor& c) { take(r.op, c, r.offset); });
      }
    }
  }

  double progress() const override {
    const auto pos = const_cast<std::ifstream&>(in_).tellg();
    return pos < 0 ? 1.0 : static_cast<double>(pos) / static_cast<double>(file_size_);
  }

 private:
  struct Record {
    uint8_t op = 0;
    uint64_t offset = 0;
    std::vector<uint8_t> body;
  };
  struct Channel {
    std::string topic, encoding;
    uint16_t schema = 0;
  };
  struct Pending {
    size_t topic;
    int64_t log_time_ns;
    std::vector<uint8_t> data;
  };

  bool read_record(Record& r) {
    r.offset = static_cast<uint64_t>(in_.tellg());
    if (r.offset >= file_size_) return false;
    if (file_size_ - r.offset == 8) return false;  // the closing magic
    uint8_t op = 0;
    uint64_t length = 0;
    if (!in_.read(reinterpret_cast<char*>(&op), 1) || !in_.read(reinterpret_cast<char*>(&length), 8)) {
      throw BagError(path_ + ": truncated record at byte " + std::to_string(r.offset) + " (end of file in its opcode or length)");
    }
    const uint64_t here = r.offset + 9;
    if (length > file_size_ - here) {
      throw BagError(path_ + ": truncated record at byte " + std::to_string(r.offset) + " (" + std::to_string(length) +
                     " bytes stated, " + std::to_string(file_size_ - here) + " left in the file)");
    }
    // A chunk's body is its compressed records plus a few fields: no record needs more than a chunk.
    if (length > kMaxChunkBytes + 4096) {
      throw BagError(path_ + ": record at byte " + std::to_string(r.offset) + " states " + std::to_string(length) +
                     " bytes, over the readers' cap of " + std::to_string(kMaxChunkBytes >> 20) + " MiB (docs/ros.md)");
    }
    r.op = op;
    r.body.resize(length);
    if (length > 0 && !in_.read(reinterpret_cast<char*>(r.body.data()), static_cast<std::streamsize>(length))) {
      throw BagError(path_ + ": cannot read record at byte " + std::to_string(r.offset));
    }
    return true;
  }

  // A record of the data section read by `f`; a body too short for its fields is a BagError
  // naming the file and the byte (found by fuzz_mcap: a 0-byte Channel record escaped as a bare
  // "need 2 bytes of value at offset 0").
  template <class F>
  void outside_chunk(const Record& r, F&& f) {
    try {
      ByteCursor c(r.body.data(), r.body.size());
      f(c);
    } catch (const ShortRead& e) {
      throw BagError(path_ + ": corrupt record at byte " + std::to_string(r.offset) + " (" + e.what() + ")");
    }
  }

  template <class F>
  void for_each_in_chunk(const Record& chunk, F&& f) {
    try {
      ByteCursor c(chunk.body.data(), chunk.body.size());
      c.skip(16);  // message start and end time
      const uint64_t uncompressed_size = c.read<uint64_t>();
      c.skip(4);  // crc
      const std::string compression = c.string_with_u32_length();
      const uint64_t records_size = c.read<uint64_t>();
      const uint8_t* records = c.take(records_size, "chunk records");
      const std::vector<uint8_t> raw = decompress_chunk(mcap_codec(compression), records, records_size, uncompressed_size);
      ByteCursor inner(raw.data(), raw.size());
      while (!inner.done()) {
        const uint8_t op = inner.read<uint8_t>();
        const uint64_t length = inner.read<uint64_t>();
        ByteCursor body(inner.take(length, "record in chunk"), length);
        f(op, body);
      }
    } catch (const ShortRead& e) {
      throw BagError(path_ + ": corrupt chunk at byte " + std::to_string(chunk.offset) + " (" + e.what() + ")");
    }
  }

  // Schema and channel records: wherever they appear (data section, chunks, summary).
  void scan_definition(uint8_t op, ByteCursor& c) {
    if (op == mcap::kSchema) {
      const uint16_t id = c.read<uint16_t>();
      schemas_[id] = c.string_with_u32_length();
    } else if (op == mcap::kChannel) {
      const uint16_t id = c.read<uint16_t>();
      if (channels_.count(id)) return;
      Channel ch;
      ch.schema = c.read<uint16_t>();
      ch.topic = c.string_with_u32_length();
      ch.encoding = c.string_with_u32_length();
      channels_[id] = ch;
      const auto schema = schemas_.find(ch.schema);
      const std::string type = schema == schemas_.end() ? "" : ros2_type_name(schema->second);
      const Serialization serialization = ch.encoding == "ros1" ? Serialization::ros1 : Serialization::cdr;
      channel_topic_[id] = topics_.size();
      for (size_t i = 0; i < topics_.size(); ++i) {
        if (topics_[i].name == ch.topic && topics_[i].type == type) channel_topic_[id] = i;  // several publishers
      }
      if (channel_topic_[id] == topics_.size()) topics_.push_back({ch.topic, type, serialization, 0});
      if (ch.encoding != "cdr" && ch.encoding != "ros1") unsupported_[id] = ch.encoding;
    } else if (op == mcap::kStatistics) {
      c.skip(8 + 2 + 4 + 4 + 4 + 4 + 8 + 8);
      const uint32_t map_size = c.read<uint32_t>();
      ByteCursor m(c.take(map_size, "channel message counts"), map_size);
      while (!m.done()) {
        const uint16_t id = m.read<uint16_t>();
        const uint64_t count = m.read<uint64_t>();
        counts_[id] = count;
      }
    }
  }

  void take(uint8_t op, ByteCursor& c, uint64_t offset) {
    if (op != mcap::kMessage) {
      scan_definition(op, c);
      return;
    }
    const uint16_t channel = c.read<uint16_t>();
    c.skip(4);  // sequence
    const uint64_t log_time = c.read<uint64_t>();
    c.skip(8);  // publish time
    const auto it = channel_topic_.find(channel);
    if (it == channel_topic_.end()) {
      throw BagError(path_ + ": message at byte " + std::to_string(offset) + " is on channel " + std::to_string(channel) +
                     ", which the file never declares");
    }
    const auto bad = unsupported_.find(channel);
    if (bad != unsupported_.end()) {
      throw BagError(path_ + ": topic '" + channels_[channel].topic + "' is encoded as '" + bad->second +
                     "'; only cdr and ros1 are understood");
    }
    Pending p{it->second, static_cast<int64_t>(log_time), {}};
    p.data.assign(c.here(), c.here() + c.remaining());
    pending_.push_back(std::move(p));
  }

  // Footer -> summary section -> schemas, channels, statistics. False when there is none.
  bool read_summary() {
    if (file_size_ < 8 + 9 + 20 + 8) return false;
    std::vector<uint8_t> tail(9 + 20 + 8);
    in_.seekg(static_cast<std::streamoff>(file_size_ - tail.size()));
    if (!in_.read(reinterpret_cast<char*>(tail.data()), static_cast<std::streamsize>(tail.size()))) return false;
    if (std::memcmp(tail.data() + 29, mcap::kMagic, 8) != 0 || tail[0] != mcap::kFooter) return false;
    uint64_t summary_start = 0;
    std::memcpy(&summary_start, tail.data() + 9, 8);
    if (summary_start == 0 || summary_start >= file_size_) return false;
    in_.seekg(static_cast<std::streamoff>(summary_start));
    Record r;
    try {
      while (read_record(r) && r.op != mcap::kFooter) {
        ByteCursor c(r.body.data(), r.body.size());
        scan_definition(r.op, c);
      }
    } catch (const std::exception&) {
      return false;
    }
    for (const auto& [id, count] : counts_) {
      if (channel_topic_.count(id)) topics_[channel_topic_[id]].message_count += count;
    }
    return !channels_.empty();
  }

  std::string path_;
  std::ifstream in_;
  uint64_t file_size_ = 0, data_start_ = 0;
  bool topics_ready_ = false, ended_ = false;
  std::vector<TopicInfo> topics_;
  std::map<uint16_t, std::string> schemas_, unsupported_;
  std::map<uint16_t, Channel> channels_;
  std::map<uint16_t, size_t> channel_topic_;
  std::map<uint16_t, uint64_t> counts_;
  std::vector<Pending> pending_;
  size_t pending_pos_ = 0;
};

}  // namespace

std::unique_ptr<BagReader> open_mcap(const std::string& path) { return std::make_unique<McapReader>(path); }

}  // namespace glassfuse::ros
