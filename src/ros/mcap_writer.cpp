#include "glassfuse/ros/mcap_writer.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/ros2_definitions.hpp"
#include "mcap_format.hpp"

namespace glassfuse::ros {

namespace {

// Appends little-endian fields to a record body.
class Body {
 public:
  template <class T>
  Body& value(T v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
    return *this;
  }
  Body& string(const std::string& s) {
    value<uint32_t>(static_cast<uint32_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
    return *this;
  }
  Body& raw(const uint8_t* p, size_t n) {
    bytes.insert(bytes.end(), p, p + n);
    return *this;
  }
  std::vector<uint8_t> bytes;
};

uint32_t crc_of(const uint8_t* data, size_t n, uint32_t crc = 0) {
  // zlib's crc32 is the CRC-32 (ISO-HDLC) the spec asks for; it takes at most 4 GiB per call.
  while (n > 0) {
    const uInt part = static_cast<uInt>(std::min<size_t>(n, 1u << 30));
    crc = static_cast<uint32_t>(crc32(crc, data, part));
    data += part;
    n -= part;
  }
  return crc;
}

std::vector<uint8_t> compress(McapCompression c, const std::vector<uint8_t>& in) {
  std::vector<uint8_t> out;
  if (c == McapCompression::zstd) {
    out.resize(ZSTD_compressBound(in.size()));
    // Level 3 (zstd's default): 640x480 depth compresses ~3x at ~10 ms per frame on this machine.
    const size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    out.resize(n);
  } else if (c == McapCompression::lz4) {
    out.resize(LZ4F_compressFrameBound(in.size(), nullptr));
    const size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), nullptr);
    if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
    out.resize(n);
  } else {
    out = in;
  }
  return out;
}

const char* compression_name(McapCompression c) {
  return c == McapCompression::zstd ? "zstd" : c == McapCompression::lz4 ? "lz4" : "";
}

}  // namespace

McapCompression parse_mcap_compression(const std::string& name) {
  if (name == "none") return McapCompression::none;
  if (name == "zstd") return McapCompression::zstd;
  if (name == "lz4") return McapCompression::lz4;
  throw std::invalid_argument("MCAP compression '" + name + "' is not none, zstd or lz4");
}

bool written_by_glassfuse(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  uint8_t head[8 + 1 + 8 + 4 + 4 + 4 + 9];  // magic, header op and length, "ros2", "glassfuse"
  if (!in.read(reinterpret_cast<char*>(head), sizeof(head))) return false;
  if (std::memcmp(head, mcap::kMagic, 8) != 0 || head[8] != mcap::kHeader) return false;
  uint32_t profile = 0;
  std::memcpy(&profile, head + 17, 4);
  if (profile > 64) return false;
  std::string rest(4 + profile + 4 + 9, '\0');
  in.seekg(17);
  if (!in.read(rest.data(), static_cast<std::streamsize>(rest.size()))) return false;
  uint32_t library = 0;
  std::memcpy(&library, rest.data() + 4 + profile, 4);
  return library == 9 && rest.compare(4 + profile + 4, 9, "glassfuse") == 0;
}

McapWriter::McapWriter(const std::string& path, McapCompression compression, size_t chunk_bytes)
    : path_(path), part_path_(path + ".part"), compression_(compression), chunk_bytes_(chunk_bytes) {
  out_.open(part_path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw BagError(part_path_ + ": cannot create");
  put(mcap::kMagic, 8);
  put_record(mcap::kHeader, Body().string("ros2").string("glassfuse").bytes);
}

McapWriter::~McapWriter() {
  if (closed_) return;
  try {
    close();
  } catch (...) {
    // Destructors must not throw; close() explicitly to see the error.
  }
}

void McapWriter::put(const void* data, size_t n) {
  out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
  crc_ = crc_of(static_cast<const uint8_t*>(data), n, crc_);
  offset_ += n;
}

void McapWriter::put_record(uint8_t op, const std::vector<uint8_t>& body) {
  const uint64_t length = body.size();
  put(&op, 1);
  put(&length, 8);
  put(body.data(), body.size());
}

uint16_t McapWriter::add_ros2_channel(const std::string& topic, const std::string& type) {
  auto it = schema_ids_.find(type);
  if (it == schema_ids_.end()) {
    const uint16_t id = static_cast<uint16_t>(schema_records_.size() + 1);  // 0 means "no schema"
    const std::string text = ros2msg_definition(type);
    Body b;
    b.value<uint16_t>(id).string(type).string("ros2msg").string(text);
    schema_records_.push_back(b.bytes);
    put_record(mcap::kSchema, b.bytes);
    it = schema_ids_.emplace(type, id).first;
  }
  const uint16_t channel = static_cast<uint16_t>(channel_records_.size());
  Body b;
  b.value<uint16_t>(channel).value<uint16_t>(it->second).string(topic).string("cdr").value<uint32_t>(0);  // no metadata
  channel_records_.push_back(b.bytes);
  channel_counts_.push_back(0);
  sequence_.push_back(0);
  put_record(mcap::kChannel, b.bytes);
  return channel;
}

void McapWriter::write(uint16_t channel, uint64_t log_time_ns, uint64_t publish_time_ns, const std::vector<uint8_t>& data) {
  if (closed_) throw BagError(path_ + ": write after close");
  if (channel >= channel_records_.size()) throw std::invalid_argument("MCAP channel " + std::to_string(channel) + " was never added");
  if (chunk_.empty()) {
    chunk_start_ = log_time_ns;
    chunk_end_ = log_time_ns;
  }
  chunk_start_ = std::min(chunk_start_, log_time_ns);
  chunk_end_ = std::max(chunk_end_, log_time_ns);
  chunk_index_[channel].emplace_back(log_time_ns, chunk_.size());
  Body b;
  b.value<uint8_t>(mcap::kMessage).value<uint64_t>(2 + 4 + 8 + 8 + data.size());
  b.value<uint16_t>(channel).value<uint32_t>(sequence_[channel]++).value<uint64_t>(log_time_ns).value<uint64_t>(publish_time_ns);
  b.raw(data.data(), data.size());
  chunk_.insert(chunk_.end(), b.bytes.begin(), b.bytes.end());
  if (message_count_ == 0) first_time_ = last_time_ = log_time_ns;
  first_time_ = std::min(first_time_, log_time_ns);
  last_time_ = std::max(last_time_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel];
  if (chunk_.size() >= chunk_bytes_) flush_chunk();
}

void McapWriter::write(const std::string& topic, const std::string& type, uint64_t log_time_ns, uint64_t publish_time_ns,
                       const std::vector<uint8_t>& data) {
  if (closed_) throw BagError(path_ + ": write after close");
  auto it = channel_ids_.find({topic, type});
  if (it == channel_ids_.end()) it = channel_ids_.emplace(std::make_pair(topic, type), add_ros2_channel(topic, type)).first;
  write(it->second, log_time_ns, publish_time_ns, data);
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  const std::vector<uint8_t> records = compress(compression_, chunk_);
  ChunkIndex index{chunk_start_, chunk_end_, offset_, 0, 0, records.size(), chunk_.size(), {}};
  Body b;
  b.value<uint64_t>(chunk_start_).value<uint64_t>(chunk_end_).value<uint64_t>(chunk_.size());
  b.value<uint32_t>(crc_of(chunk_.data(), chunk_.size())).string(compression_name(compression_));
  b.value<uint64_t>(records.size()).raw(records.data(), records.size());
  put_record(mcap::kChunk, b.bytes);
  index.length = offset_ - index.offset;
  const uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    index.index_offsets[channel] = offset_;
    Body m;
    m.value<uint16_t>(channel).value<uint32_t>(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) m.value<uint64_t>(time).value<uint64_t>(at);
    put_record(mcap::kMessageIndex, m.bytes);
  }
  index.index_length = offset_ - indexes_start;
  chunks_.push_back(index);
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  put_record(mcap::kDataEnd, Body().value<uint32_t>(crc_).bytes);

  // Summary: schemas, channels, statistics, chunk indexes; each group located by a summary offset.
  const uint64_t summary_start = offset_;
  crc_ = 0;
  struct Group {
    uint8_t op;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](uint8_t op, const std::vector<std::vector<uint8_t>>& records) {
    if (records.empty()) return;
    const uint64_t start = offset_;
    for (const auto& r : records) put_record(op, r);
    groups.push_back({op, start, offset_ - start});
  };
  group(mcap::kSchema, schema_records_);
  group(mcap::kChannel, channel_records_);
  {
    Body s;
    s.value<uint64_t>(message_count_).value<uint16_t>(static_cast<uint16_t>(schema_records_.size()));
    s.value<uint32_t>(static_cast<uint32_t>(channel_records_.size())).value<uint32_t>(0).value<uint32_t>(0);
    s.value<uint32_t>(static_cast<uint32_t>(chunks_.size())).value<uint64_t>(first_time_).value<uint64_t>(last_time_);
    s.value<uint32_t>(static_cast<uint32_t>(channel_counts_.size() * 10));
    for (size_t c = 0; c < channel_counts_.size(); ++c) s.value<uint16_t>(static_cast<uint16_t>(c)).value<uint64_t>(channel_counts_[c]);
    group(mcap::kStatistics, {s.bytes});
  }
  std::vector<std::vector<uint8_t>> chunk_records;
  for (const auto& c : chunks_) {
    Body b;
    b.value<uint64_t>(c.start_time).value<uint64_t>(c.end_time).value<uint64_t>(c.offset).value<uint64_t>(c.length);
    b.value<uint32_t>(static_cast<uint32_t>(c.index_offsets.size() * 10));
    for (const auto& [channel, at] : c.index_offsets) b.value<uint16_t>(channel).value<uint64_t>(at);
    b.value<uint64_t>(c.index_length).string(compression_name(compression_));
    b.value<uint64_t>(c.compressed_size).value<uint64_t>(c.uncompressed_size);
    chunk_records.push_back(b.bytes);
  }
  group(mcap::kChunkIndex, chunk_records);
  const uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    put_record(mcap::kSummaryOffset, Body().value<uint8_t>(g.op).value<uint64_t>(g.start).value<uint64_t>(g.length).bytes);
  }
  // Footer: its CRC covers the summary through the footer's own offset fields.
  const uint8_t op = mcap::kFooter;
  const uint64_t length = 8 + 8 + 4;
  put(&op, 1);
  put(&length, 8);
  put(&summary_start, 8);
  put(&summary_offset_start, 8);
  const uint32_t summary_crc = crc_;
  put(&summary_crc, 4);
  put(mcap::kMagic, 8);
  out_.close();
  if (!out_) throw BagError(part_path_ + ": write failed (disk full?)");
  std::filesystem::rename(part_path_, path_);
}

}  // namespace glassfuse::ros
