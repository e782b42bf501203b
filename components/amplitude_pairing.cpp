#include "glassfuse/components/amplitude_pairing.hpp"

#include <algorithm>
#include <utility>

#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/ros/glassfuse_messages.hpp"

namespace glassfuse {

namespace {

int64_t stamp_of(const sensor_msgs::msg::Image& image) {
  return static_cast<int64_t>(image.header().stamp().sec()) * 1000000000LL +
         static_cast<int64_t>(image.header().stamp().nanosec());
}

}  // namespace

AmplitudePairing::AmplitudePairing(std::chrono::nanoseconds wait, size_t keep) : wait_(wait), store_(std::max<size_t>(keep, 1)) {}

AmplitudePairing::Stored* AmplitudePairing::find(int64_t stamp_ns) {
  for (Stored& s : store_) {
    if (s.full && s.stamp_ns == stamp_ns) return &s;
  }
  return nullptr;
}

void AmplitudePairing::hand_on_held(const Deliver& deliver) {
  holding_ = false;
  ++counts_.missing;
  deliver(held_);
}

void AmplitudePairing::depth(msg::DepthFrame& frame, bool amplitude_live, Clock::time_point now, const Deliver& deliver) {
  if (holding_) hand_on_held(deliver);
  const int64_t stamp = msg_conversion::to_nanoseconds(frame.header().stamp());
  // Amplitudes older than this frame belonged to frames already gone: they will never be taken.
  for (Stored& s : store_) {
    if (s.full && s.stamp_ns < stamp) {
      s.full = false;
      ++counts_.unmatched;
    }
  }
  if (Stored* s = find(stamp)) {
    ros::attach_amplitude(s->image, frame);
    s->full = false;
    ++counts_.paired;
    deliver(frame);
    return;
  }
  if (!amplitude_live) {
    deliver(frame);  // a depth-only camera: nothing to wait for, nothing missing
    return;
  }
  std::swap(held_, frame);  // the caller's buffer cycles back through deliver()
  holding_ = true;
  held_stamp_ns_ = stamp;
  deadline_ = now + wait_;
}

void AmplitudePairing::amplitude(sensor_msgs::msg::Image& image, const Deliver& deliver) {
  const int64_t stamp = stamp_of(image);
  if (holding_ && stamp == held_stamp_ns_) {
    ros::attach_amplitude(image, held_);
    holding_ = false;
    ++counts_.paired;
    deliver(held_);
    return;
  }
  if (holding_ && stamp > held_stamp_ns_) hand_on_held(deliver);
  Stored* slot = find(stamp);  // a repeated stamp replaces its image
  if (slot == nullptr) {  // a free slot, else the oldest image goes
    slot = &store_.front();
    for (Stored& s : store_) {
      if (!s.full) {
        slot = &s;
        break;
      }
      if (s.stamp_ns < slot->stamp_ns) slot = &s;
    }
    if (slot->full) ++counts_.unmatched;
  }
  slot->stamp_ns = stamp;
  slot->full = true;
  std::swap(slot->image, image);
}

std::optional<AmplitudePairing::Clock::time_point> AmplitudePairing::expire(Clock::time_point now, const Deliver& deliver) {
  if (holding_ && now >= deadline_) hand_on_held(deliver);
  if (!holding_) return std::nullopt;
  return deadline_;
}

}  // namespace glassfuse
