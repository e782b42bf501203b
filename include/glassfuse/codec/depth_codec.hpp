#pragma once
// Lossless compression of a depth image for a radio link. Each row is predicted from its left
// neighbour (the first pixel from the one above), the residuals' bytes are split into planes
// (all low bytes, then all high bytes) and the planes go through zstd. The image comes back bit
// for bit. Works on any pixel size of 1, 2 or 4 bytes (16UC1 millimetres, 32FC1 metres as their
// bit patterns). A DepthCompressor reuses its zstd context and buffers: no allocation per frame
// once warm.
//
// Two formats, named as CompressedFusedDepth::depth_format carries them:
// - "zstd-zigzag-delta-planes" (what the node sends): each residual, read as a signed word, is
//   zigzag-mapped (0, -1, 1, -2, ... -> 0, 1, 2, 3, ...) before the split, so a small residual
//   of either sign has small low bytes and zero high bytes. On the suite's frames this is 20 %
//   smaller and zstd runs a third faster than without it (docs/qos.md).
// - "zstd-delta-planes" (nodes before): the residual's bytes as they are (a small negative one
//   has 0xFF high bytes). Still decoded, and encodable for comparison.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

struct ZSTD_CCtx_s;
struct ZSTD_DCtx_s;

namespace glassfuse::codec {

enum class DepthFormat { kZigzagDeltaPlanes, kDeltaPlanes };

inline constexpr const char* kDepthFormat = "zstd-zigzag-delta-planes";
inline constexpr const char* kDepthFormatDeltaPlanes = "zstd-delta-planes";

const char* depth_format_name(DepthFormat format);
std::optional<DepthFormat> parse_depth_format(const std::string& name);

class DepthCompressor {
 public:
  // zstd level: 1 is the fastest of the regular levels; negative levels trade size for speed.
  explicit DepthCompressor(int level = 1, DepthFormat format = DepthFormat::kZigzagDeltaPlanes);
  ~DepthCompressor();
  DepthCompressor(const DepthCompressor&) = delete;
  DepthCompressor& operator=(const DepthCompressor&) = delete;

  DepthFormat format() const { return format_; }

  // `pixels` is height rows of width * bytes_per_pixel bytes, `stride` bytes apart. Replaces `out`.
  void compress(const uint8_t* pixels, size_t width, size_t height, size_t stride, size_t bytes_per_pixel,
                std::vector<uint8_t>& out);

 private:
  int level_;
  DepthFormat format_;
  ZSTD_CCtx_s* context_ = nullptr;
  std::vector<uint8_t> planes_;
};

class DepthDecompressor {
 public:
  DepthDecompressor();
  ~DepthDecompressor();
  DepthDecompressor(const DepthDecompressor&) = delete;
  DepthDecompressor& operator=(const DepthDecompressor&) = delete;

  // Writes width * height * bytes_per_pixel bytes, rows packed. False with `reason` if the data is
  // corrupt or does not decode to exactly that size.
  bool decompress(const uint8_t* data, size_t size, size_t width, size_t height, size_t bytes_per_pixel,
                  std::vector<uint8_t>& out, std::string& reason,
                  DepthFormat format = DepthFormat::kZigzagDeltaPlanes);

 private:
  ZSTD_DCtx_s* context_ = nullptr;
  std::vector<uint8_t> planes_;
};

}  // namespace glassfuse::codec
