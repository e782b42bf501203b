#pragma once
// Lossless compression of a depth image for a radio link. Each row is predicted from its left
// neighbour (the first pixel from the one above), the residuals' bytes are split into planes
// (all low bytes, then all high bytes: depth residuals are small, so the high plane is mostly
// 0x00/0xFF) and the planes go through zstd. The image comes back bit for bit. Works on any
// pixel size of 1, 2 or 4 bytes (16UC1 millimetres, 32FC1 metres as their bit patterns).
// A DepthCompressor reuses its zstd context and buffers: no allocation per frame once warm.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

struct ZSTD_CCtx_s;
struct ZSTD_DCtx_s;

namespace glassfuse::codec {

inline constexpr const char* kDepthFormat = "zstd-delta-planes";

class DepthCompressor {
 public:
  // zstd level: 1 is the fastest of the regular levels; negative levels trade size for speed.
  explicit DepthCompressor(int level = 1);
  ~DepthCompressor();
  DepthCompressor(const DepthCompressor&) = delete;
  DepthCompressor& operator=(const DepthCompressor&) = delete;

  // `pixels` is height rows of width * bytes_per_pixel bytes, `stride` bytes apart. Replaces `out`.
  void compress(const uint8_t* pixels, size_t width, size_t height, size_t stride, size_t bytes_per_pixel,
                std::vector<uint8_t>& out);

 private:
  int level_;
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
                  std::vector<uint8_t>& out, std::string& reason);

 private:
  ZSTD_DCtx_s* context_ = nullptr;
  std::vector<uint8_t> planes_;
};

}  // namespace glassfuse::codec
