#include "glassfuse/codec/mask_codec.hpp"

#include <algorithm>
#include <cstring>

namespace glassfuse::codec {

namespace {

void put_varint(uint64_t value, std::vector<uint8_t>& out) {
  while (value >= 0x80) {
    out.push_back(static_cast<uint8_t>(value | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<uint8_t>(value));
}

bool get_varint(const uint8_t*& p, const uint8_t* end, uint64_t& value) {
  value = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (p == end) return false;
    const uint8_t byte = *p++;
    value |= static_cast<uint64_t>(byte & 0x7f) << shift;
    if ((byte & 0x80) == 0) return true;
  }
  return false;
}

}  // namespace

namespace {

constexpr uint64_t kOnes = 0x0101010101010101ull;

// Whether any byte of `w` is zero (the classic bit trick: exact, no false positives).
bool has_zero_byte(uint64_t w) { return ((w - kOnes) & ~w & (kOnes << 7)) != 0; }

uint64_t load_word(const uint8_t* p) {
  uint64_t w;
  std::memcpy(&w, p, sizeof w);
  return w;
}

// End of the run of zeros starting at `i`. A mask is mostly long runs, so it skips 8 bytes at a time.
size_t end_of_zeros(const uint8_t* mask, size_t i, size_t pixels) {
  while (i + 8 <= pixels && load_word(mask + i) == 0) i += 8;
  while (i < pixels && mask[i] == 0) ++i;
  return i;
}

// End of the run of non-zero pixels starting at `i`; adds those that are not 255 to `not_binary`.
size_t end_of_glass(const uint8_t* mask, size_t i, size_t pixels, size_t& not_binary) {
  while (i + 8 <= pixels) {
    const uint64_t w = load_word(mask + i);
    if (has_zero_byte(w)) break;
    if (w != ~uint64_t{0}) {
      for (size_t b = 0; b < 8; ++b) not_binary += mask[i + b] != 255;
    }
    i += 8;
  }
  for (; i < pixels && mask[i] != 0; ++i) not_binary += mask[i] != 255;
  return i;
}

}  // namespace

size_t encode_mask_rle(const uint8_t* mask, size_t pixels, std::vector<uint8_t>& out) {
  out.clear();  // keeps the capacity
  size_t not_binary = 0;
  size_t i = 0;
  // Runs alternate, zeros first (possibly empty); the last run ends at the last pixel.
  while (true) {
    const size_t zeros_end = end_of_zeros(mask, i, pixels);
    put_varint(zeros_end - i, out);
    if (zeros_end == pixels) break;
    const size_t glass_end = end_of_glass(mask, zeros_end, pixels, not_binary);
    put_varint(glass_end - zeros_end, out);
    if (glass_end == pixels) break;
    i = glass_end;
  }
  return not_binary;
}

bool decode_mask_rle(const uint8_t* data, size_t size, size_t pixels, std::vector<uint8_t>& out, std::string& reason) {
  out.resize(pixels);
  const uint8_t* p = data;
  const uint8_t* end = data + size;
  size_t filled = 0;
  uint8_t value = 0;
  while (p != end) {
    uint64_t run = 0;
    if (!get_varint(p, end, run)) {
      reason = "mask run-length data ends inside a varint";
      return false;
    }
    if (run > pixels - filled) {
      reason = "mask runs exceed " + std::to_string(pixels) + " pixels";
      return false;
    }
    std::fill(out.begin() + static_cast<std::ptrdiff_t>(filled), out.begin() + static_cast<std::ptrdiff_t>(filled + run), value);
    filled += run;
    value = value == 0 ? 255 : 0;
  }
  if (filled != pixels) {
    reason = "mask runs cover " + std::to_string(filled) + " of " + std::to_string(pixels) + " pixels";
    return false;
  }
  return true;
}

}  // namespace glassfuse::codec
