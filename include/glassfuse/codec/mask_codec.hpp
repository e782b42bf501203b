#pragma once
// Run-length coding of a binary glass mask: alternating runs of 0 and 255, starting with 0 (a
// leading run may be empty), each run length as an unsigned LEB128 varint. A 640x480 mask with a
// few panes is tens of bytes instead of 307,200. The node's masks are 0/255 only; any other
// non-zero value is coded as 255 (counted by the return value, so a caller can say so).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace glassfuse::codec {

inline constexpr const char* kMaskFormat = "rle-leb128";

// Replaces `out`; returns how many pixels were neither 0 nor 255 (coded as 255).
size_t encode_mask_rle(const uint8_t* mask, size_t pixels, std::vector<uint8_t>& out);

// Writes exactly `pixels` bytes; false with `reason` if the runs do not add up to that.
bool decode_mask_rle(const uint8_t* data, size_t size, size_t pixels, std::vector<uint8_t>& out, std::string& reason);

}  // namespace glassfuse::codec
