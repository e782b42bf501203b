#pragma once
// The one size cap of a depth image read from outside: a dataset's camera (dataset.yaml, its PNGs),
// a bag's Image and compressedDepth messages. Import, process and replay therefore agree: import
// never writes a dataset that process refuses. Larger than any ToF sensor (the largest, 1024x1024)
// by far; small enough that the largest image, as 32FC1, is 64 MiB.
#include <cstdint>
#include <cstring>
#include <string>

namespace glassfuse {

constexpr uint32_t kMaxImageSide = 8192;                   // width and height each
constexpr uint64_t kMaxImagePixels = uint64_t{4096} * 4096;  // width x height

// Empty when width x height is within the cap, else why not ("30000x30000 is above ...").
inline std::string image_size_problem(uint64_t width, uint64_t height) {
  if (width == 0 || height == 0) return std::to_string(width) + "x" + std::to_string(height) + " is empty";
  if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxImagePixels) {
    return std::to_string(width) + "x" + std::to_string(height) + " is above the image cap (" + std::to_string(kMaxImageSide) +
           " a side, " + std::to_string(kMaxImagePixels) + " pixels)";
  }
  return {};
}

// Width, height, bit depth and colour type from a PNG's IHDR chunk, read before decoding, so a
// small file claiming a huge image is refused without allocating it.
struct PngHeader {
  uint32_t width = 0, height = 0;
  int bit_depth = 0, colour_type = 0;
};

// False when `bytes` (at least 33 of them) do not start with a PNG signature and an IHDR chunk.
inline bool parse_png_header(const uint8_t* bytes, size_t size, PngHeader& out) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 8 + 8 + 13 || std::memcmp(bytes, kSignature, 8) != 0 || std::memcmp(bytes + 12, "IHDR", 4) != 0) return false;
  const auto be32 = [&](size_t at) {
    return (uint32_t{bytes[at]} << 24) | (uint32_t{bytes[at + 1]} << 16) | (uint32_t{bytes[at + 2]} << 8) | uint32_t{bytes[at + 3]};
  };
  out.width = be32(16);
  out.height = be32(20);
  out.bit_depth = bytes[24];
  out.colour_type = bytes[25];
  return true;
}

}  // namespace glassfuse
