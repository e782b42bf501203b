#pragma once
// The ROS 2 wire's depth and amplitude (IR intensity) images come on two topics; this pairs them by
// header stamp (docs/ros2.md, "The amplitude image"). A depth frame never waits long for its
// amplitude: at most `wait`, and never when no amplitude writer is matched; one that goes on without
// is counted. The clock is passed in, so the rules are tested without DDS or sleeping.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "DepthFrame.h"
#include "glassfuse/ros/messages.hpp"

namespace glassfuse {

class AmplitudePairing {
 public:
  using Clock = std::chrono::steady_clock;
  // Takes the frame (it may swap it out); called for every depth frame, paired or not.
  using Deliver = std::function<void(msg::DepthFrame&)>;
  struct Counts {
    uint64_t paired = 0;     // depth frames handed on with the amplitude of their stamp
    uint64_t missing = 0;    // handed on without: their amplitude did not come within the wait
    uint64_t unmatched = 0;  // amplitude images no depth frame of their stamp took
  };

  // `keep`: amplitude images kept for depth frames still to come (a driver that sends the
  // amplitude first is a frame ahead at most).
  explicit AmplitudePairing(std::chrono::nanoseconds wait, size_t keep = 4);

  // A depth frame. With its amplitude already here it goes on at once with it; with no amplitude
  // writer matched (`amplitude_live` false) at once without; otherwise it is held until its
  // amplitude comes or `wait` has passed (expire()). A frame still held goes on first, without:
  // a newer depth frame means its amplitude is not coming.
  void depth(msg::DepthFrame& frame, bool amplitude_live, Clock::time_point now, const Deliver& deliver);
  // An amplitude image, swapped into the pairing's store (so buffers recycle). An amplitude newer
  // than the held frame's stamp means the held frame's was lost (a topic keeps its order).
  void amplitude(sensor_msgs::msg::Image& image, const Deliver& deliver);
  // Hands on the held frame, without amplitude, once its wait is over. The held frame's deadline,
  // if one is still held.
  std::optional<Clock::time_point> expire(Clock::time_point now, const Deliver& deliver);

  const Counts& counts() const { return counts_; }

 private:
  struct Stored {
    int64_t stamp_ns = 0;
    bool full = false;
    sensor_msgs::msg::Image image;
  };
  void hand_on_held(const Deliver& deliver);  // without amplitude
  Stored* find(int64_t stamp_ns);

  std::chrono::nanoseconds wait_;
  std::vector<Stored> store_;
  msg::DepthFrame held_;
  bool holding_ = false;
  int64_t held_stamp_ns_ = 0;
  Clock::time_point deadline_{};
  Counts counts_;
};

}  // namespace glassfuse
