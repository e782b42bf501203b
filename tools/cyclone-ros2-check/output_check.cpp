#include "output_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace cyclone_check {

namespace {

constexpr size_t kMaxErrors = 8;
constexpr const char* kCameraFrame = "tof";

int64_t stamp_ns(int32_t sec, uint32_t nanosec) { return static_cast<int64_t>(sec) * 1000000000LL + nanosec; }

uint16_t depth_at(const std::vector<uint8_t>& bytes, size_t pixel) {
  return static_cast<uint16_t>(bytes[2 * pixel] | (bytes[2 * pixel + 1] << 8));
}

}  // namespace

bool CheckSummary::passed() const {
  return sent > 0 && complete == sent && unknown_stamps == 0 && duplicates == 0 && bad_format == 0 &&
         seq_breaks == 0 && glass_found == glass_expected;
}

void OutputCheck::error(std::string text) {
  if (errors_.size() < kMaxErrors) errors_.push_back(std::move(text));
}

void OutputCheck::sent(int index, int32_t sec, uint32_t nanosec) {
  FrameOutcome& f = frames_[stamp_ns(sec, nanosec)];
  f.index = index;
  f.sec = sec;
  f.nanosec = nanosec;
  f.sent_at = std::chrono::steady_clock::now();
}

void OutputCheck::note_complete(FrameOutcome& f) {
  if (f.fused && f.mask && f.detections) f.complete_at = std::chrono::steady_clock::now();
}

FrameOutcome* OutputCheck::frame_for(const std_msgs_msg_dds__Header_& header, const char* topic) {
  const auto found = frames_.find(stamp_ns(header.stamp_.sec_, header.stamp_.nanosec_));
  if (found == frames_.end()) {
    ++unknown_stamps_;
    error(std::string(topic) + ": stamp " + std::to_string(header.stamp_.sec_) + "." +
          std::to_string(header.stamp_.nanosec_) + " is no sent frame's");
    return nullptr;
  }
  if (header.frame_id_ == nullptr || std::strcmp(header.frame_id_, kCameraFrame) != 0) {
    ++bad_format_;
    error(std::string(topic) + ": frame_id '" + (header.frame_id_ ? header.frame_id_ : "") + "', expected '" +
          kCameraFrame + "'");
    return nullptr;
  }
  return &found->second;
}

bool OutputCheck::image_format(const sensor_msgs_msg_dds__Image_& image, const char* topic, const char* encoding,
                               uint32_t bytes_per_pixel) {
  std::string why;
  if (image.encoding_ == nullptr || std::strcmp(image.encoding_, encoding) != 0) {
    why = std::string("encoding '") + (image.encoding_ ? image.encoding_ : "") + "', expected '" + encoding + "'";
  } else if (image.width_ != Scene::kWidth || image.height_ != Scene::kHeight) {
    why = std::to_string(image.width_) + "x" + std::to_string(image.height_) + ", expected " +
          std::to_string(Scene::kWidth) + "x" + std::to_string(Scene::kHeight);
  } else if (image.step_ != Scene::kWidth * bytes_per_pixel) {
    why = "step " + std::to_string(image.step_) + ", expected " + std::to_string(Scene::kWidth * bytes_per_pixel);
  } else if (image.data_._length != image.step_ * image.height_) {
    why = std::to_string(image.data_._length) + " data bytes, expected step x height = " +
          std::to_string(image.step_ * image.height_);
  } else if (image.is_bigendian_ != 0 && bytes_per_pixel > 1) {
    why = "big-endian";
  }
  if (why.empty()) return true;
  ++bad_format_;
  error(std::string(topic) + ": " + why);
  return false;
}

void OutputCheck::on_fused(const sensor_msgs_msg_dds__Image_& image) {
  FrameOutcome* f = frame_for(image.header_, "fused_depth");
  if (f == nullptr || !image_format(image, "fused_depth", "16UC1", 2)) return;
  if (f->fused) {
    ++duplicates_;
    return;
  }
  f->fused = true;
  const int64_t key = stamp_ns(f->sec, f->nanosec);
  fused_bytes_[key].assign(image.data_._buffer, image.data_._buffer + image.data_._length);
  compare_images(*f);
  note_complete(*f);
}

void OutputCheck::on_mask(const sensor_msgs_msg_dds__Image_& image) {
  FrameOutcome* f = frame_for(image.header_, "glass_mask");
  if (f == nullptr || !image_format(image, "glass_mask", "mono8", 1)) return;
  const uint8_t* begin = image.data_._buffer;
  const uint8_t* end = begin + image.data_._length;
  if (std::find_if(begin, end, [](uint8_t m) { return m != 0 && m != 255; }) != end) {
    ++bad_format_;
    error("glass_mask: a value other than 0 and 255");
    return;
  }
  if (f->mask) {
    ++duplicates_;
    return;
  }
  f->mask = true;
  const int64_t key = stamp_ns(f->sec, f->nanosec);
  mask_bytes_[key].assign(begin, end);
  compare_images(*f);
  note_complete(*f);
}

void OutputCheck::compare_images(FrameOutcome& f) {
  const int64_t key = stamp_ns(f.sec, f.nanosec);
  const auto fused = fused_bytes_.find(key);
  const auto mask = mask_bytes_.find(key);
  if (fused == fused_bytes_.end() || mask == mask_bytes_.end()) return;
  for (uint32_t v = 0; v < Scene::kHeight; ++v) {
    for (uint32_t u = 0; u < Scene::kWidth; ++u) {
      const size_t i = static_cast<size_t>(v) * Scene::kWidth + u;
      const uint16_t out = depth_at(fused->second, i);
      if (mask->second[i] == 255) {
        if (scene_.pane.contains(static_cast<int>(u), static_cast<int>(v))) {
          ++f.mask_in_pane;
        } else {
          ++f.mask_outside_pane;
        }
        if (std::abs(static_cast<int>(out) - scene_.pane_mm) > kFillToleranceMm) ++f.filled_off_pane_depth;
      } else if (out != depth_at(input_, i)) {
        ++f.changed_unmasked;
      }
    }
  }
  f.images_compared = true;
  fused_bytes_.erase(fused);
  mask_bytes_.erase(mask);
}

void OutputCheck::on_detections(const glassfuse_msgs_msg_dds__GlassDetections_& m) {
  FrameOutcome* f = frame_for(m.header_, "detections");
  if (f == nullptr) return;
  if (f->detections) {
    ++duplicates_;
    return;
  }
  f->detections = true;
  f->seq = m.seq_;
  f->panes = m.detections_._length;
  if (m.detections_._length > 0) {
    const auto& d = m.detections_._buffer[0];
    f->pane_depth_m = d.depth_;
    const Pane& p = scene_.pane;
    f->region_is_pane = d.region_.x_offset_ == static_cast<uint32_t>(p.x) &&
                        d.region_.y_offset_ == static_cast<uint32_t>(p.y) &&
                        d.region_.width_ == static_cast<uint32_t>(p.width) &&
                        d.region_.height_ == static_cast<uint32_t>(p.height);
  }
  note_complete(*f);
}

bool OutputCheck::all_back() const {
  return std::all_of(frames_.begin(), frames_.end(),
                     [](const auto& f) { return f.second.fused && f.second.mask && f.second.detections; });
}

bool OutputCheck::back(int32_t sec, uint32_t nanosec) const {
  const auto f = frames_.find(stamp_ns(sec, nanosec));
  return f != frames_.end() && f->second.fused && f->second.mask && f->second.detections;
}

CheckSummary OutputCheck::summary(int expect_glass_from) const {
  CheckSummary s;
  s.unknown_stamps = unknown_stamps_;
  s.duplicates = duplicates_;
  s.bad_format = bad_format_;
  s.errors = errors_;
  s.min_mask_in_pane = UINT64_MAX;
  const uint64_t pane_pixels = static_cast<uint64_t>(scene_.pane.width) * scene_.pane.height;
  bool first_seq = true;
  std::vector<double> latencies_ms;
  for (const auto& [stamp, f] : frames_) {
    ++s.sent;
    s.fused += f.fused;
    s.mask += f.mask;
    s.detections += f.detections;
    const bool complete = f.fused && f.mask && f.detections;
    s.complete += complete;
    if (complete) latencies_ms.push_back(std::chrono::duration<double, std::milli>(f.complete_at - f.sent_at).count());
    if (f.detections) {
      const int64_t offset = static_cast<int64_t>(f.seq) - f.index;
      if (first_seq) {
        s.seq_offset = offset;
        first_seq = false;
      } else if (offset != s.seq_offset) {
        ++s.seq_breaks;
      }
    }
    if (f.index < expect_glass_from) continue;
    ++s.glass_expected;
    if (!complete || !f.images_compared) continue;
    s.min_mask_in_pane = std::min(s.min_mask_in_pane, f.mask_in_pane);
    s.max_mask_outside = std::max(s.max_mask_outside, f.mask_outside_pane);
    s.max_filled_off_depth = std::max(s.max_filled_off_depth, f.filled_off_pane_depth);
    s.max_changed_unmasked = std::max(s.max_changed_unmasked, f.changed_unmasked);
    const bool glass = f.panes >= 1 && f.region_is_pane && std::fabs(f.pane_depth_m - scene_.sonar_m) < 0.02f &&
                       f.mask_in_pane >= static_cast<uint64_t>(kMinPaneCoverage * static_cast<double>(pane_pixels)) &&
                       f.mask_outside_pane == 0 && f.filled_off_pane_depth == 0 && f.changed_unmasked == 0;
    s.glass_found += glass;
  }
  if (s.min_mask_in_pane == UINT64_MAX) s.min_mask_in_pane = 0;
  if (!latencies_ms.empty()) {
    std::sort(latencies_ms.begin(), latencies_ms.end());
    s.latency_p50_ms = latencies_ms[latencies_ms.size() / 2];
    s.latency_max_ms = latencies_ms.back();
  }
  return s;
}

}  // namespace cyclone_check
