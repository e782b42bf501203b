#pragma once
// FusedDepth <-> CompressedFusedDepth (the radio-link stream). Both directions keep their codec
// state and buffers, so a warm converter allocates nothing per frame.
#include <cstdint>
#include <string>

#include "CompressedFusedDepth.h"
#include "FusedDepth.h"
#include "glassfuse/codec/depth_codec.hpp"

namespace glassfuse::msg_conversion {

class FusedCompressor {
 public:
  // The depth format to send (docs/qos.md); the older one only to compare against.
  explicit FusedCompressor(codec::DepthFormat format = codec::DepthFormat::kZigzagDeltaPlanes) : depth_(1, format) {}

  // Fills `out` from `fused` (whose sizes the node made, so they add up); returns the number of
  // mask pixels that were neither 0 nor 255 (sent as 255).
  size_t compress(const msg::FusedDepth& fused, uint64_t publish_seq, msg::CompressedFusedDepth& out);

 private:
  codec::DepthCompressor depth_;
};

class FusedDecompressor {
 public:
  // Decodes either depth format (codec::parse_depth_format).
  // False with `reason` for an unknown format or encoding, sizes that do not add up, or corrupt data.
  bool decompress(const msg::CompressedFusedDepth& in, msg::FusedDepth& out, std::string& reason);

 private:
  codec::DepthDecompressor depth_;
};

}  // namespace glassfuse::msg_conversion
