#include "glassfuse/depth_image.hpp"

#include "glassfuse/errors.hpp"

namespace glassfuse {

std::optional<DepthEncoding> parse_encoding(std::string_view text) {
  if (text == "16UC1" || text == "mono16") return DepthEncoding::kMillimetres16U;
  if (text == "32FC1") return DepthEncoding::kMetres32F;
  return std::nullopt;
}

std::string_view encoding_name(DepthEncoding encoding) {
  return encoding == DepthEncoding::kMillimetres16U ? "16UC1" : "32FC1";
}

int encoding_cv_type(DepthEncoding encoding) {
  return encoding == DepthEncoding::kMillimetres16U ? CV_16UC1 : CV_32FC1;
}

int encoding_bytes_per_pixel(DepthEncoding encoding) {
  return encoding == DepthEncoding::kMillimetres16U ? 2 : 4;
}

const char* input_error_name(InputErrorCode code) {
  switch (code) {
    case InputErrorCode::kEmptyImage: return "empty_image";
    case InputErrorCode::kUnsupportedEncoding: return "unsupported_encoding";
    case InputErrorCode::kSizeMismatch: return "size_mismatch";
    case InputErrorCode::kBadIntrinsics: return "bad_intrinsics";
  }
  return "unknown";
}

}  // namespace glassfuse
