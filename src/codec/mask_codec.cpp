#include "glassfuse/codec/mask_codec.hpp"

#include <algorithm>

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

size_t encode_mask_rle(const uint8_t* mask, size_t pixels, std::vector<uint8_t>& out) {
  out.clear();  // keeps the capacity
  size_t not_binary = 0;
  bool on = false;  // the first run is of zeros
  uint64_t run = 0;
  for (size_t i = 0; i < pixels; ++i) {
    const bool v = mask[i] != 0;
    if (mask[i] != 0 && mask[i] != 255) ++not_binary;
    if (v != on) {
      put_varint(run, out);
      on = v;
      run = 0;
    }
    ++run;
  }
  put_varint(run, out);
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
