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

// Zigzag: the residual as a signed word, mapped 0, -1, 1, -2, ... -> 0, 1, 2, 3, ... (unsigned
// arithmetic throughout, so it is defined for every bit pattern and exactly invertible).
template <class Word>
Word zigzag(Word residual) {
  constexpr unsigned kTop = 8 * sizeof(Word) - 1;
  return static_cast<Word>(static_cast<Word>(residual << 1) ^ static_cast<Word>(0u - (residual >> kTop)));
}

template <class Word>
Word unzigzag(Word code) {
  return static_cast<Word>(static_cast<Word>(code >> 1) ^ static_cast<Word>(0u - (code & 1u)));
}

template <class Word, bool kZigzag>
void store(Word residual, uint8_t* planes, size_t n, size_t i) {
  const Word code = kZigzag ? zigzag(residual) : residual;
  for (size_t b = 0; b < sizeof(Word); ++b) planes[b * n + i] = static_cast<uint8_t>(code >> (8 * b));
}

// The first pixel of a row is predicted from the one above, the others from their left
// neighbour; the inner loop reads both from the row, so it has no carried dependency and the
// compiler vectorises it (5x faster than one loop carrying the previous value).
template <class Word, bool kZigzag>
void to_planes(const uint8_t* pixels, size_t width, size_t height, size_t stride, uint8_t* planes) {
  const size_t n = width * height;
  for (size_t y = 0; y < height; ++y) {
    const uint8_t* row = pixels + y * stride;
    const size_t o = y * width;
    if (width == 0) continue;
    const Word first = load<Word>(row), above = y > 0 ? load<Word>(row - stride) : Word(0);
    store<Word, kZigzag>(static_cast<Word>(first - above), planes, n, o);
    for (size_t x = 1; x < width; ++x) {
      const Word residual = static_cast<Word>(load<Word>(row + x * sizeof(Word)) - load<Word>(row + (x - 1) * sizeof(Word)));
      store<Word, kZigzag>(residual, planes, n, o + x);
    }
  }
}

template <class Word, bool kZigzag>
void from_planes(const uint8_t* planes, size_t width, size_t height, uint8_t* pixels) {
  const size_t n = width * height;
  const size_t row_bytes = width * sizeof(Word);
  for (size_t y = 0; y < height; ++y) {
    uint8_t* row = pixels + y * row_bytes;
    Word previous = y > 0 ? load<Word>(row - row_bytes) : Word(0);
    for (size_t x = 0; x < width; ++x) {
      const size_t i = y * width + x;
      Word code = 0;
      for (size_t b = 0; b < sizeof(Word); ++b) code = static_cast<Word>(code | (Word(planes[b * n + i]) << (8 * b)));
      const Word v = static_cast<Word>(previous + (kZigzag ? unzigzag(code) : code));
      std::memcpy(row + x * sizeof(Word), &v, sizeof v);
      previous = v;
    }
  }
}

template <bool kZigzag>
void split(const uint8_t* pixels, size_t width, size_t height, size_t stride, size_t bytes_per_pixel, uint8_t* planes) {
  switch (bytes_per_pixel) {
    case 1: to_planes<uint8_t, kZigzag>(pixels, width, height, stride, planes); break;
    case 2: to_planes<uint16_t, kZigzag>(pixels, width, height, stride, planes); break;
    default: to_planes<uint32_t, kZigzag>(pixels, width, height, stride, planes); break;
  }
}

template <bool kZigzag>
void join(const uint8_t* planes, size_t width, size_t height, size_t bytes_per_pixel, uint8_t* pixels) {
  switch (bytes_per_pixel) {
    case 1: from_planes<uint8_t, kZigzag>(planes, width, height, pixels); break;
    case 2: from_planes<uint16_t, kZigzag>(planes, width, height, pixels); break;
    default: from_planes<uint32_t, kZigzag>(planes, width, height, pixels); break;
  }
}

bool supported(size_t bytes_per_pixel) { return bytes_per_pixel == 1 || bytes_per_pixel == 2 || bytes_per_pixel == 4; }

}  // namespace

const char* depth_format_name(DepthFormat format) {
  return format == DepthFormat::kZigzagDeltaPlanes ? kDepthFormat : kDepthFormatDeltaPlanes;
}

std::optional<DepthFormat> parse_depth_format(const std::string& name) {
  if (name == kDepthFormat) return DepthFormat::kZigzagDeltaPlanes;
  if (name == kDepthFormatDeltaPlanes) return DepthFormat::kDeltaPlanes;
  return std::nullopt;
}

DepthCompressor::DepthCompressor(int level, DepthFormat format)
    : level_(level), format_(format), context_(ZSTD_createCCtx()) {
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
  if (format_ == DepthFormat::kZigzagDeltaPlanes) {
    split<true>(pixels, width, height, stride, bytes_per_pixel, planes_.data());
  } else {
    split<false>(pixels, width, height, stride, bytes_per_pixel, planes_.data());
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
                                   size_t bytes_per_pixel, std::vector<uint8_t>& out, std::string& reason,
                                   DepthFormat format) {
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
  if (format == DepthFormat::kZigzagDeltaPlanes) {
    join<true>(planes_.data(), width, height, bytes_per_pixel, out.data());
  } else {
    join<false>(planes_.data(), width, height, bytes_per_pixel, out.data());
  }
  return true;
}

}  // namespace glassfuse::codec
