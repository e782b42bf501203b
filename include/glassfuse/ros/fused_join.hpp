#pragma once
// The ROS 2 wire carries one fused frame as three messages (fused depth, glass mask, detections),
// each on its own topic and stamped as the frame. FusedJoin puts them back together by stamp, in
// whatever order they arrive. A frame still incomplete when `max_pending` newer frames have begun
// is given up and counted (a lost message of it); a part that does not fit its frame is counted too.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "FusedDepth.h"
#include "glassfuse/ros/messages.hpp"
#include "glassfuse_msgs_GlassDetections.h"

namespace glassfuse::ros {

class FusedJoin {
 public:
  explicit FusedJoin(size_t max_pending = 8) : max_pending_(max_pending) {}

  // Each returns the frame that this part completed, if it did.
  std::optional<msg::FusedDepth> add_depth(sensor_msgs::msg::Image&& depth);
  std::optional<msg::FusedDepth> add_mask(sensor_msgs::msg::Image&& mask);
  std::optional<msg::FusedDepth> add_detections(glassfuse_msgs::msg::GlassDetections&& detections);

  uint64_t incomplete() const { return incomplete_; }  // frames given up with a part missing
  uint64_t mismatched() const { return mismatched_; }  // complete frames whose parts disagreed (sizes)
  const std::string& last_error() const { return last_error_; }

 private:
  struct Parts {
    std::optional<sensor_msgs::msg::Image> depth, mask;
    std::optional<glassfuse_msgs::msg::GlassDetections> detections;
  };
  Parts* slot(const std_msgs::msg::Header& header);  // null: a part of a frame given up already
  std::optional<msg::FusedDepth> complete(int64_t stamp_ns);
  template <class Part>
  std::optional<msg::FusedDepth> add(Part&& part, std::optional<Part> Parts::*member);  // one part, by stamp

  size_t max_pending_;
  std::map<int64_t, Parts> pending_;  // by stamp, oldest first
  uint64_t incomplete_ = 0, mismatched_ = 0;
  std::string last_error_;
};

}  // namespace glassfuse::ros
