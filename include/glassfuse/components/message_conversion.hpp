#pragma once
// IDL messages <-> the library's types. The frame view wraps the message's bytes (no copy), so the
// message must outlive it. Refusals carry a reason code the component counts.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "DepthFrame.h"
#include "Diagnostics.h"
#include "FusedDepth.h"
#include "Range.h"
#include "glassfuse/depth_image.hpp"

namespace glassfuse {
struct PipelineResult;
}

namespace glassfuse::msg_conversion {

int64_t to_nanoseconds(const msg::Time& stamp);
int64_t wall_clock_ns();  // system clock: what stamps and latencies are measured against
msg::Time to_time(int64_t stamp_ns);

// A view on a DepthFrame, or the reason it cannot be read: "unsupported_encoding", "size_mismatch"
// (data shorter or longer than height * step, step below width * bytes per pixel, zero or
// oversized width/height) or "bad_intrinsics" (non-finite or non-positive focal lengths).
// The optional amplitude plane is checked on its own: one that does not add up leaves the view's
// amplitude empty (the frame is processed from depth alone) and names why in `amplitude_reason`:
// "amplitude_unsupported_encoding" (not "mono16"/"16UC1", or bytes without an encoding) or
// "amplitude_size_mismatch" (not height * amplitude_step bytes, a step below width * 2 or odd).
struct FrameCheck {
  std::optional<DepthFrameView> view;
  const char* reason = nullptr;
  std::string detail;
  const char* amplitude_reason = nullptr;
  std::string amplitude_detail;
};
FrameCheck view_depth_frame(const msg::DepthFrame& frame);

// True if the frame is wider or taller than the limits, or holds more data than a frame within
// them could (4 bytes per pixel, the widest encoding), whatever its header claims.
bool exceeds_size_limit(const msg::DepthFrame& frame, int max_width, int max_height);
bool exceeds_size_limit(uint32_t width, uint32_t height, size_t bytes, int max_width, int max_height);
// Frees the frame's pixel buffers (clear() would keep their capacity).
void release_buffers(msg::DepthFrame& frame);

// A sonar reading, or the reason it cannot be used: "range_not_finite", "range_limits" (min/max not
// finite or min >= max). A finite reading outside [min, max] is kept: the pipeline then skips the
// filter and counts the frame as "sonar_invalid", as the sensor's "no echo" maximum should be.
struct RangeCheck {
  std::optional<SonarReading> reading;
  const char* reason = nullptr;
};
RangeCheck read_range(const msg::Range& range);

// Fills `out` from a pipeline result, reusing its buffers. `out.header` is the input's header.
void fill_fused_depth(const msg::DepthFrame& input, const PipelineResult& result, uint32_t processing_us,
                      msg::FusedDepth& out);

// A DepthFrame message of a CV_16UC1 (mm) or CV_32FC1 (m) image, with the amplitude plane
// ("mono16") when `amplitude` is not empty (std::invalid_argument unless it is CV_16UC1 of the
// depth's size); empty, the message carries none.
void fill_depth_frame(const cv::Mat& depth, const CameraIntrinsics& intrinsics, int64_t stamp_ns, uint64_t seq,
                      const std::string& frame_id, msg::DepthFrame& out, const cv::Mat& amplitude = cv::Mat());

// The fused depth as millimetres (CV_16UC1, converted from 32FC1 if needed) and the mask (CV_8UC1);
// false with `reason` if the message's sizes do not add up.
bool read_fused_depth(const msg::FusedDepth& fused, cv::Mat& depth_mm, cv::Mat& mask, std::string& reason);

// Diagnostics counters ("superseded" -> 3) as their message, in name order.
std::vector<msg::Counter> to_counters(const std::map<std::string, uint64_t>& counters);

}  // namespace glassfuse::msg_conversion
