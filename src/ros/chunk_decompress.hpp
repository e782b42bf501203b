#pragma once
// The one decompressor of the bag readers' chunks (MCAP: none, zstd, lz4; ROS 1: none, lz4, bz2).
// A chunk states its uncompressed size; a file may lie. The stated size is refused before anything
// is allocated when it is above kMaxChunkBytes or above what the chunk's compressed bytes can
// expand to (their count times the codec's maximum ratio), and the output buffer grows only as the
// data really decompresses, so a small file claiming a huge chunk costs nothing.
#include <cstdint>
#include <string>
#include <vector>

namespace glassfuse::ros {

// The largest uncompressed chunk read (docs/ros.md): the largest image message the readers accept
// (kMaxImagePixels of 32FC1, 64 MiB) plus 16 MiB, since a writer closes a chunk after the message
// that took it over its target size (768 KiB for ros2 bag, 4 MiB for the mcap CLI and ours). Not
// more: the MCAP reader holds a chunk and the messages it copies out of it at once, and 2 x 80 MiB
// keeps import's peak under 300 MB (measured 2026-12, docs/ros.md).
constexpr uint64_t kMaxChunkBytes = uint64_t{80} << 20;

enum class ChunkCodec { none, zstd, lz4, bz2 };

// The most bytes one byte of the codec's input can become: none 1; lz4 255 (a match length byte
// adds at most 255); zstd 32768 (a 4-byte RLE block gives 128 KiB); bz2 ~46 million (run-length
// coding twice): for zstd and bz2 the cap is the real bound.
uint64_t max_expansion(ChunkCodec codec);
const char* codec_name(ChunkCodec codec);

// Exactly `stated` bytes from `size` bytes of `codec` data; throws ShortRead (byte_cursor.hpp)
// naming the sizes when `stated` is out of bounds or the data does not decompress to it.
std::vector<uint8_t> decompress_chunk(ChunkCodec codec, const uint8_t* data, size_t size, uint64_t stated);

}  // namespace glassfuse::ros
