#include "glassfuse/ros/fused_join.hpp"

#include "glassfuse/ros/glassfuse_messages.hpp"

namespace glassfuse::ros {

FusedJoin::Parts* FusedJoin::slot(const std_msgs::msg::Header& header) {
  const int64_t stamp = to_nanoseconds(header.stamp());
  if (const auto it = pending_.find(stamp); it != pending_.end()) return &it->second;
  if (pending_.size() >= max_pending_) {
    // A part of a frame older than every pending one, when they fill the window: that frame was
    // given up already.
    if (stamp < pending_.begin()->first) return nullptr;
    pending_.erase(pending_.begin());  // the oldest frame will not be completed any more
    ++incomplete_;
  }
  return &pending_[stamp];
}

std::optional<msg::FusedDepth> FusedJoin::complete(int64_t stamp_ns) {
  const auto it = pending_.find(stamp_ns);
  if (it == pending_.end() || !it->second.depth || !it->second.mask || !it->second.detections) return std::nullopt;
  Parts parts = std::move(it->second);
  pending_.erase(it);
  try {
    return fused_depth_from(*parts.depth, *parts.mask, *parts.detections);
  } catch (const MessageError& e) {
    ++mismatched_;
    last_error_ = e.what();
    return std::nullopt;
  }
}

template <class Part>
std::optional<msg::FusedDepth> FusedJoin::add(Part&& part, std::optional<Part> Parts::*member) {
  const int64_t stamp = to_nanoseconds(part.header().stamp());
  Parts* parts = slot(part.header());
  if (parts == nullptr) return std::nullopt;
  parts->*member = std::move(part);
  return complete(stamp);
}

std::optional<msg::FusedDepth> FusedJoin::add_depth(sensor_msgs::msg::Image&& depth) {
  return add(std::move(depth), &Parts::depth);
}

std::optional<msg::FusedDepth> FusedJoin::add_mask(sensor_msgs::msg::Image&& mask) {
  return add(std::move(mask), &Parts::mask);
}

std::optional<msg::FusedDepth> FusedJoin::add_detections(glassfuse_msgs::msg::GlassDetections&& detections) {
  return add(std::move(detections), &Parts::detections);
}

}  // namespace glassfuse::ros
