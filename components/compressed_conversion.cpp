#include "glassfuse/components/compressed_conversion.hpp"

#include "glassfuse/codec/mask_codec.hpp"
#include "glassfuse/depth_image.hpp"

namespace glassfuse::msg_conversion {

namespace {
constexpr uint32_t kMaxCompressedSide = 8192;  // as for DepthFrame: guards the size products
}

size_t FusedCompressor::compress(const msg::FusedDepth& fused, uint64_t publish_seq, msg::CompressedFusedDepth& out) {
  out.header(fused.header());
  out.publish_seq(publish_seq);
  out.width(fused.width());
  out.height(fused.height());
  out.encoding(fused.encoding());
  // Compared first: assigning from a char pointer would build (and allocate) a string each frame.
  const char* depth_format = codec::depth_format_name(depth_.format());
  if (out.depth_format() != depth_format) out.depth_format(depth_format);
  const size_t w = fused.width(), h = fused.height();
  const size_t bpp = w > 0 ? fused.step() / w : 0;
  depth_.compress(fused.depth().data(), w, h, fused.step(), bpp, out.depth());
  if (out.mask_format() != codec::kMaskFormat) out.mask_format(codec::kMaskFormat);
  const size_t not_binary = codec::encode_mask_rle(fused.glass_mask().data(), fused.glass_mask().size(), out.glass_mask());
  out.detections() = fused.detections();  // plain structs: assignment reuses the capacity
  out.sonar_used(fused.sonar_used());
  out.sonar_range(fused.sonar_range());
  out.processing_us(fused.processing_us());
  return not_binary;
}

bool FusedDecompressor::decompress(const msg::CompressedFusedDepth& in, msg::FusedDepth& out, std::string& reason) {
  const auto encoding = parse_encoding(in.encoding());
  if (!encoding) {
    reason = "unsupported encoding '" + in.encoding() + "'";
    return false;
  }
  const auto depth_format = codec::parse_depth_format(in.depth_format());
  if (!depth_format || in.mask_format() != codec::kMaskFormat) {
    reason = "unknown format depth '" + in.depth_format() + "' mask '" + in.mask_format() + "'";
    return false;
  }
  const size_t w = in.width(), h = in.height();
  if (w == 0 || h == 0 || w > kMaxCompressedSide || h > kMaxCompressedSide) {
    reason = "bad size " + std::to_string(w) + "x" + std::to_string(h);
    return false;
  }
  const size_t bpp = static_cast<size_t>(encoding_bytes_per_pixel(*encoding));
  if (!depth_.decompress(in.depth().data(), in.depth().size(), w, h, bpp, out.depth(), reason, *depth_format)) return false;
  if (!codec::decode_mask_rle(in.glass_mask().data(), in.glass_mask().size(), w * h, out.glass_mask(), reason)) return false;
  out.header(in.header());
  out.width(in.width());
  out.height(in.height());
  out.encoding(in.encoding());
  out.step(static_cast<uint32_t>(w * bpp));
  out.detections() = in.detections();
  out.sonar_used(in.sonar_used());
  out.sonar_range(in.sonar_range());
  out.processing_us(in.processing_us());
  return true;
}

}  // namespace glassfuse::msg_conversion
