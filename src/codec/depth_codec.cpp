#include "glassfuse/codec/depth_codec.hpp"

#include <zstd.h>

#include <cstring>
#include <stdexcept>

namespace glassfuse::codec {

namespace {

// Little-endian words of 1, 2 or 4 bytes; arithmetic modulo 2^(8 * bpp), so the inverse is exact.
template <class Word>
Word load(const uint8_t* p) {
  Word w;
  std::memcpy(&w, p, sizeof w);
  return w;
}

template <class Word>
void to_planes(const uint8_t* pixels, size_t width, size_t height, size_t stride, uint8_t* planes) {
  const size_t n = width * height;
  for (size_t y = 0; y < height; ++y) {
    const uint8_t* row = pixels + y * stride;
    const uint8_t* above = y > 0 ? row - stride : nullptr;
    for (size_t x = 0; x < width; ++x) {
      const Word v = load<Word>(row + x * sizeof(Word));
      const Word prediction = x > 0 ? load<Word>(row + (x - 1) * sizeof(Word)) : (above ? load<Word>(above) : Word(0));
      const Word residual = static_cast<Word>(v - prediction);
      const size_t i = y * width + x;
      for (size_t b = 0; b < sizeof(Word); ++b) planes[b * n + i] = static_cast<uint8_t>(residual >> (8 * b));
    }
  }
}

template <class Word>
void from_planes(const uint8_t* planes, size_t width, size_t height, uint8_t* pixels) {
  const size_t n = width * height;
  const size_t row_bytes = width * sizeof(Word);
  for (size_t y = 0; y < height; ++y) {
    uint8_t* row = pixels + y * row_bytes;
    Word previous = y > 0 ? load<Word>(row - row_bytes) : Word(0);
    for (size_t x = 0; x < width; ++x) {
      const size_t i = y * width + x;
      Word residual = 0;
      for (size_t b = 0; b < sizeof(Word); ++b) residual = static_cast<Word>(residual | (Word(planes[b * n + i]) << (8 * b)));
      const Word v = static_cast<Word>(previous + residual);
      std::memcpy(row + x * sizeof(Word), &v, sizeof v);
      previous = v;
    }
  }
}

bool supported(size_t bytes_per_pixel) { return bytes_per_pixel == 1 || bytes_per_pixel == 2 || bytes_per_pixel == 4; }

}  // namespace

DepthCompressor::DepthCompressor(int level) : level_(level), context_(ZSTD_createCCtx()) {
  if (context_ == nullptr) throw std::runtime_error("zstd: cannot create a compression context");
}

DepthCompressor::~DepthCompressor() { ZSTD_freeCCtx(context_); }

void DepthCompressor::compress(const uint8_t* pixels, size_t width, size_t height, size_t stride,
                               size_t bytes_per_pixel, std::vector<uint8_t>& out) {
  if (!supported(bytes_per_pixel) || stride < width * bytes_per_pixel) {
    throw std::invalid_argument("depth codec: unsupported pixel size or stride");
  }
  const size_t bytes = width * height * bytes_per_pixel;
  planes_.resize(bytes);
  switch (bytes_per_pixel) {
    case 1: to_planes<uint8_t>(pixels, width, height, stride, planes_.data()); break;
    case 2: to_planes<uint16_t>(pixels, width, height, stride, planes_.data()); break;
    default: to_planes<uint32_t>(pixels, width, height, stride, planes_.data()); break;
  }
  // resize() keeps the capacity of earlier frames, so a warm vector is not reallocated.
  out.resize(ZSTD_compressBound(bytes));
  const size_t written = ZSTD_compressCCtx(context_, out.data(), out.size(), planes_.data(), bytes, level_);
  if (ZSTD_isError(written)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(written));
  out.resize(written);
}

DepthDecompressor::DepthDecompressor() : context_(ZSTD_createDCtx()) {
  if (context_ == nullptr) throw std::runtime_error("zstd: cannot create a decompression context");
}

DepthDecompressor::~DepthDecompressor() { ZSTD_freeDCtx(context_); }

bool DepthDecompressor::decompress(const uint8_t* data, size_t size, size_t width, size_t height,
                                   size_t bytes_per_pixel, std::vector<uint8_t>& out, std::string& reason) {
  if (!supported(bytes_per_pixel)) {
    reason = "unsupported pixel size " + std::to_string(bytes_per_pixel);
    return false;
  }
  const size_t bytes = width * height * bytes_per_pixel;
  const unsigned long long content = ZSTD_getFrameContentSize(data, size);
  if (content == ZSTD_CONTENTSIZE_ERROR || content == ZSTD_CONTENTSIZE_UNKNOWN || content != bytes) {
    reason = "compressed depth does not hold " + std::to_string(bytes) + " B";
    return false;
  }
  planes_.resize(bytes);
  const size_t got = ZSTD_decompressDCtx(context_, planes_.data(), bytes, data, size);
  if (ZSTD_isError(got) || got != bytes) {
    reason = std::string("corrupt compressed depth (") + (ZSTD_isError(got) ? ZSTD_getErrorName(got) : "short") + ")";
    return false;
  }
  out.resize(bytes);
  switch (bytes_per_pixel) {
    case 1: from_planes<uint8_t>(planes_.data(), width, height, out.data()); break;
    case 2: from_planes<uint16_t>(planes_.data(), width, height, out.data()); break;
    default: from_planes<uint32_t>(planes_.data(), width, height, out.data()); break;
  }
  return true;
}

}  // namespace glassfuse::codec
