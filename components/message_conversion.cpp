#include "glassfuse/components/message_conversion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "glassfuse/pipeline.hpp"

namespace glassfuse::msg_conversion {

namespace {
constexpr uint32_t kMaxSide = 8192;  // larger than any ToF sensor; guards width * step overflow
}

int64_t to_nanoseconds(const msg::Time& stamp) {
  return static_cast<int64_t>(stamp.sec()) * 1000000000LL + static_cast<int64_t>(stamp.nanosec());
}

int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

msg::Time to_time(int64_t stamp_ns) {
  msg::Time t;
  int64_t sec = stamp_ns / 1000000000LL;
  int64_t nsec = stamp_ns % 1000000000LL;
  if (nsec < 0) {  // floor, as builtin_interfaces/Time keeps nanosec in [0, 1e9)
    nsec += 1000000000LL;
    sec -= 1;
  }
  t.sec(static_cast<int32_t>(sec));
  t.nanosec(static_cast<uint32_t>(nsec));
  return t;
}

namespace {

bool is_amplitude_encoding(const std::string& encoding) { return encoding == "mono16" || encoding == "16UC1"; }

// The amplitude plane of a frame whose depth is valid, or an empty Mat with the reason in `check`.
cv::Mat view_amplitude(const msg::DepthFrame& frame, FrameCheck& check) {
  const std::string& encoding = frame.amplitude_encoding();
  if (encoding.empty() && frame.amplitude().empty()) return cv::Mat();  // none sent: not a fault
  if (!is_amplitude_encoding(encoding)) {
    check.amplitude_reason = "amplitude_unsupported_encoding";
    check.amplitude_detail = "amplitude encoding '" + encoding + "' with " + std::to_string(frame.amplitude().size()) +
                             " B (expected mono16 or 16UC1); frame processed from depth alone";
    return cv::Mat();
  }
  const uint64_t width = frame.width(), height = frame.height(), step = frame.amplitude_step();
  if (step < width * 2 || step % 2 != 0 || frame.amplitude().size() != height * step) {
    check.amplitude_reason = "amplitude_size_mismatch";
    check.amplitude_detail = "amplitude step " + std::to_string(step) + " with " +
                             std::to_string(frame.amplitude().size()) + " B for a " + std::to_string(width) + "x" +
                             std::to_string(height) + " frame; frame processed from depth alone";
    return cv::Mat();
  }
  return cv::Mat(static_cast<int>(height), static_cast<int>(width), CV_16UC1,
                 const_cast<uint8_t*>(frame.amplitude().data()), static_cast<size_t>(step));
}

}  // namespace

FrameCheck view_depth_frame(const msg::DepthFrame& frame) {
  FrameCheck check;
  const auto encoding = parse_encoding(frame.encoding());
  if (!encoding) {
    check.reason = "unsupported_encoding";
    check.detail = "encoding '" + frame.encoding() + "' (expected 16UC1 or 32FC1)";
    return check;
  }
  const uint64_t width = frame.width(), height = frame.height(), step = frame.step();
  const uint64_t row_bytes = width * static_cast<uint64_t>(encoding_bytes_per_pixel(*encoding));
  if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide || step < row_bytes ||
      step % static_cast<uint64_t>(encoding_bytes_per_pixel(*encoding)) != 0 || frame.data().size() != height * step) {
    check.reason = "size_mismatch";
    check.detail = std::to_string(width) + "x" + std::to_string(height) + " step " + std::to_string(step) + " with " +
                   std::to_string(frame.data().size()) + " B of data";
    return check;
  }
  const bool intrinsics_ok = std::isfinite(frame.fx()) && std::isfinite(frame.fy()) && std::isfinite(frame.cx()) &&
                             std::isfinite(frame.cy()) && frame.fx() > 0.f && frame.fy() > 0.f;
  if (!intrinsics_ok) {
    check.reason = "bad_intrinsics";
    check.detail = "fx " + std::to_string(frame.fx()) + ", fy " + std::to_string(frame.fy());
    return check;
  }
  DepthFrameView view;
  // The pipeline only reads the input; the const_cast lets cv::Mat wrap the message's bytes.
  view.depth = cv::Mat(static_cast<int>(height), static_cast<int>(width), encoding_cv_type(*encoding),
                       const_cast<uint8_t*>(frame.data().data()), static_cast<size_t>(step));
  view.amplitude = view_amplitude(frame, check);
  view.intrinsics = {frame.fx(), frame.fy(), frame.cx(), frame.cy()};
  view.stamp_ns = to_nanoseconds(frame.header().stamp());
  check.view = view;
  return check;
}

bool exceeds_size_limit(const msg::DepthFrame& frame, int max_width, int max_height) {
  // The amplitude plane (2 B per pixel) may not be larger than such a frame's depth either.
  return exceeds_size_limit(frame.width(), frame.height(), std::max(frame.data().size(), frame.amplitude().size()),
                            max_width, max_height);
}

bool exceeds_size_limit(uint32_t width, uint32_t height, size_t bytes, int max_width, int max_height) {
  const uint64_t max_bytes = static_cast<uint64_t>(max_width) * static_cast<uint64_t>(max_height) * 4u;
  return width > static_cast<uint32_t>(max_width) || height > static_cast<uint32_t>(max_height) || bytes > max_bytes;
}

void release_buffers(msg::DepthFrame& frame) {
  std::vector<uint8_t>().swap(frame.data());
  std::vector<uint8_t>().swap(frame.amplitude());
}

RangeCheck read_range(const msg::Range& range) {
  RangeCheck check;
  if (!std::isfinite(range.range())) {
    check.reason = "range_not_finite";
    return check;
  }
  if (!std::isfinite(range.min_range()) || !std::isfinite(range.max_range()) || range.min_range() >= range.max_range()) {
    check.reason = "range_limits";
    return check;
  }
  SonarReading reading;
  reading.range_m = range.range();
  reading.min_range_m = range.min_range();
  reading.max_range_m = range.max_range();
  reading.stamp_ns = to_nanoseconds(range.header().stamp());
  check.reading = reading;
  return check;
}

namespace {

// Copies a continuous-or-not Mat into a byte sequence, reusing its capacity; nothing to copy when
// the Mat is the sequence's own memory (Pipeline::set_output).
void copy_bytes(const cv::Mat& image, std::vector<uint8_t>& out) {
  const size_t row = image.cols * image.elemSize();
  const size_t bytes = row * static_cast<size_t>(image.rows);
  if (image.isContinuous() && image.data == out.data() && out.size() == bytes) return;
  out.resize(bytes);
  for (int y = 0; y < image.rows; ++y) std::memcpy(out.data() + row * y, image.ptr(y), row);
}

// Sets, or clears (empty `amplitude`), the frame's amplitude plane.
void set_amplitude(const cv::Mat& amplitude, msg::DepthFrame& out) {
  if (amplitude.empty()) {
    out.amplitude_encoding("");
    out.amplitude_step(0);
    out.amplitude().clear();  // keeps its capacity for the next frame that has one
    return;
  }
  out.amplitude_encoding("mono16");
  out.amplitude_step(static_cast<uint32_t>(amplitude.cols * 2));
  copy_bytes(amplitude, out.amplitude());
}

}  // namespace

void fill_fused_depth(const msg::DepthFrame& input, const PipelineResult& result, uint32_t processing_us,
                      msg::FusedDepth& out) {
  out.header(input.header());
  out.width(static_cast<uint32_t>(result.fused.cols));
  out.height(static_cast<uint32_t>(result.fused.rows));
  out.encoding(input.encoding());
  out.step(static_cast<uint32_t>(result.fused.cols * result.fused.elemSize()));
  copy_bytes(result.fused, out.depth());
  copy_bytes(result.mask, out.glass_mask());
  auto& detections = out.detections();
  detections.resize(result.detections.size());
  for (size_t i = 0; i < result.detections.size(); ++i) {
    const GlassDetection& d = result.detections[i];
    msg::GlassDetection& m = detections[i];
    m.u(d.pixel.x);
    m.v(d.pixel.y);
    m.depth(d.depth_m);
    m.normal({static_cast<float>(d.plane.normal.x()), static_cast<float>(d.plane.normal.y()),
              static_cast<float>(d.plane.normal.z())});
    m.plane_offset(static_cast<float>(d.plane.offset));
    m.track_id(d.track_id);
    m.hits(d.hits);
    m.region().x_offset(static_cast<uint32_t>(d.region.x));
    m.region().y_offset(static_cast<uint32_t>(d.region.y));
    m.region().width(static_cast<uint32_t>(d.region.width));
    m.region().height(static_cast<uint32_t>(d.region.height));
    m.filled_pixels(d.filled_pixels);
    m.circularity(d.circularity);
    m.empty_ratio(d.empty_ratio);
    m.source(static_cast<uint8_t>(d.source));
  }
  out.sonar_used(result.sonar == SonarStatus::kUsed);
  out.sonar_range(result.sonar == SonarStatus::kUsed ? static_cast<float>(result.sonar_range_m) : std::nanf(""));
  out.processing_us(processing_us);
}

void fill_depth_frame(const cv::Mat& depth, const CameraIntrinsics& intrinsics, int64_t stamp_ns, uint64_t seq,
                      const std::string& frame_id, msg::DepthFrame& out, const cv::Mat& amplitude) {
  if (!amplitude.empty() && (amplitude.type() != CV_16UC1 || amplitude.size() != depth.size())) {
    throw std::invalid_argument("amplitude must be CV_16UC1 of the depth's size " + std::to_string(depth.cols) + "x" +
                                std::to_string(depth.rows));
  }
  out.header().stamp(to_time(stamp_ns));
  out.header().frame_id(frame_id);
  out.header().seq(seq);
  out.width(static_cast<uint32_t>(depth.cols));
  out.height(static_cast<uint32_t>(depth.rows));
  out.encoding(depth.type() == CV_32FC1 ? "32FC1" : "16UC1");
  out.step(static_cast<uint32_t>(depth.cols * depth.elemSize()));
  out.fx(static_cast<float>(intrinsics.fx));
  out.fy(static_cast<float>(intrinsics.fy));
  out.cx(static_cast<float>(intrinsics.cx));
  out.cy(static_cast<float>(intrinsics.cy));
  copy_bytes(depth, out.data());
  set_amplitude(amplitude, out);
}

bool read_fused_depth(const msg::FusedDepth& fused, cv::Mat& depth_mm, cv::Mat& mask, std::string& reason) {
  const auto encoding = parse_encoding(fused.encoding());
  if (!encoding) {
    reason = "unsupported encoding '" + fused.encoding() + "'";
    return false;
  }
  const size_t w = fused.width(), h = fused.height();
  const size_t bpp = static_cast<size_t>(encoding_bytes_per_pixel(*encoding));
  if (w == 0 || h == 0 || fused.step() != w * bpp || fused.depth().size() != h * w * bpp ||
      fused.glass_mask().size() != w * h) {
    reason = "sizes do not add up (" + std::to_string(w) + "x" + std::to_string(h) + ")";
    return false;
  }
  const cv::Mat depth(static_cast<int>(h), static_cast<int>(w), encoding_cv_type(*encoding),
                      const_cast<uint8_t*>(fused.depth().data()));
  if (*encoding == DepthEncoding::kMillimetres16U) {
    depth.copyTo(depth_mm);
  } else {
    depth_mm.create(depth.size(), CV_16UC1);
    for (int y = 0; y < depth.rows; ++y) {
      for (int x = 0; x < depth.cols; ++x) {
        depth_mm.at<uint16_t>(y, x) = DepthTraits<uint16_t>::from_metres(DepthTraits<float>::to_metres(depth.at<float>(y, x)));
      }
    }
  }
  cv::Mat(static_cast<int>(h), static_cast<int>(w), CV_8UC1, const_cast<uint8_t*>(fused.glass_mask().data())).copyTo(mask);
  return true;
}

std::vector<msg::Counter> to_counters(const std::map<std::string, uint64_t>& counters) {
  std::vector<msg::Counter> out;
  for (const auto& [reason, count] : counters) {
    msg::Counter c;
    c.reason(reason);
    c.count(count);
    out.push_back(c);
  }
  return out;
}

}  // namespace glassfuse::msg_conversion
