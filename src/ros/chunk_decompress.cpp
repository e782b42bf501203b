#include "chunk_decompress.hpp"

#include <bzlib.h>
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <memory>

#include "byte_cursor.hpp"

namespace glassfuse::ros {

namespace {

std::string mib(uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

// Runs `step(out, room, done) -> bytes produced` into a buffer whose capacity is reserved at the
// stated size (address space only: no page is touched) and whose size grows 1 MiB at a time as the
// data really decompresses. A lie within the bounds costs no memory, an honest chunk no copy (a
// doubling buffer held old and new at once: 137 MiB for a 73 MiB chunk).
template <class Step>
std::vector<uint8_t> grow_into(uint64_t stated, const char* codec, Step&& step) {
  constexpr size_t kStep = size_t{1} << 20;
  std::vector<uint8_t> out;
  out.reserve(static_cast<size_t>(stated) + 1);  // + 1: room to see data beyond the stated size
  size_t produced = 0;
  while (true) {
    const size_t room = static_cast<size_t>(std::min<uint64_t>(kStep, stated + 1 - produced));
    out.resize(produced + room);
    bool done = false;
    produced += step(out.data() + produced, room, done);
    if (produced > stated) {
      throw ShortRead(std::string(codec) + " chunk decompresses to more than its stated " + std::to_string(stated) + " bytes");
    }
    if (done) break;
  }
  if (produced != stated) {
    throw ShortRead(std::string(codec) + " chunk decompresses to " + std::to_string(produced) + " bytes, not its stated " +
                    std::to_string(stated));
  }
  out.resize(produced);
  return out;
}

std::vector<uint8_t> zstd(const uint8_t* data, size_t size, uint64_t stated) {
  std::unique_ptr<ZSTD_DCtx, size_t (*)(ZSTD_DCtx*)> ctx(ZSTD_createDCtx(), ZSTD_freeDCtx);
  if (!ctx) throw ShortRead("zstd: no context");
  ZSTD_inBuffer in{data, size, 0};
  return grow_into(stated, "zstd", [&](uint8_t* at, size_t room, bool& done) {
    ZSTD_outBuffer out{at, room, 0};
    const size_t r = ZSTD_decompressStream(ctx.get(), &out, &in);
    if (ZSTD_isError(r)) throw ShortRead(std::string("zstd chunk is corrupt: ") + ZSTD_getErrorName(r));
    done = r == 0 || (in.pos == in.size && out.pos < room);  // frame complete, or input exhausted
    return out.pos;
  });
}

std::vector<uint8_t> lz4(const uint8_t* data, size_t size, uint64_t stated) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) throw ShortRead("lz4: no context");
  std::unique_ptr<LZ4F_dctx, LZ4F_errorCode_t (*)(LZ4F_dctx*)> ctx(raw, LZ4F_freeDecompressionContext);
  size_t consumed_total = 0;
  return grow_into(stated, "lz4", [&](uint8_t* at, size_t room, bool& done) {
    size_t produced = room, consumed = size - consumed_total;
    const size_t r = LZ4F_decompress(ctx.get(), at, &produced, data + consumed_total, &consumed, nullptr);
    if (LZ4F_isError(r)) throw ShortRead(std::string("lz4 chunk is corrupt: ") + LZ4F_getErrorName(r));
    consumed_total += consumed;
    done = r == 0 || (consumed_total == size && produced < room);
    return produced;
  });
}

std::vector<uint8_t> bz2(const uint8_t* data, size_t size, uint64_t stated) {
  bz_stream s;
  std::memset(&s, 0, sizeof(s));
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) throw ShortRead("bz2: no context");
  std::unique_ptr<bz_stream, int (*)(bz_stream*)> guard(&s, BZ2_bzDecompressEnd);
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(data));
  s.avail_in = static_cast<unsigned>(std::min<size_t>(size, 0xffffffffu));
  return grow_into(stated, "bz2", [&](uint8_t* at, size_t room, bool& done) {
    s.next_out = reinterpret_cast<char*>(at);
    s.avail_out = static_cast<unsigned>(std::min<size_t>(room, 0xffffffffu));
    const unsigned before = s.avail_out;
    const int r = BZ2_bzDecompress(&s);
    if (r != BZ_OK && r != BZ_STREAM_END) throw ShortRead("bz2 chunk is corrupt (error " + std::to_string(r) + ")");
    const size_t produced = before - s.avail_out;
    done = r == BZ_STREAM_END || (s.avail_in == 0 && s.avail_out > 0);
    return produced;
  });
}

}  // namespace

uint64_t max_expansion(ChunkCodec codec) {
  switch (codec) {
    case ChunkCodec::none: return 1;
    case ChunkCodec::lz4: return 255;
    case ChunkCodec::zstd: return 32768;
    case ChunkCodec::bz2: return 45899235;
  }
  return 1;
}

const char* codec_name(ChunkCodec codec) {
  switch (codec) {
    case ChunkCodec::none: return "uncompressed";
    case ChunkCodec::lz4: return "lz4";
    case ChunkCodec::zstd: return "zstd";
    case ChunkCodec::bz2: return "bz2";
  }
  return "?";
}

std::vector<uint8_t> decompress_chunk(ChunkCodec codec, const uint8_t* data, size_t size, uint64_t stated) {
  if (stated > kMaxChunkBytes) {
    throw ShortRead("chunk states " + std::to_string(stated) + " uncompressed bytes, over the readers' cap of " +
                    mib(kMaxChunkBytes) + " (docs/ros.md)");
  }
  // Frame headers may add a few dozen bytes of their own; 64 covers lz4's and zstd's.
  const uint64_t possible = (uint64_t{size} + 64) * max_expansion(codec);
  if (codec == ChunkCodec::none ? stated != size : stated > possible) {
    throw ShortRead("chunk states " + std::to_string(stated) + " uncompressed bytes, more than its " + std::to_string(size) +
                    " " + codec_name(codec) + " bytes can hold");
  }
  switch (codec) {
    case ChunkCodec::none: return std::vector<uint8_t>(data, data + size);
    case ChunkCodec::zstd: return zstd(data, size, stated);
    case ChunkCodec::lz4: return lz4(data, size, stated);
    case ChunkCodec::bz2: return bz2(data, size, stated);
  }
  return {};
}

}  // namespace glassfuse::ros
