#pragma once
// One client's outgoing messages, bounded: when the client reads slower than the server publishes,
// the oldest data messages are dropped (a viewer wants the newest frame, not a growing delay) and
// counted. Control messages (advertise, status, parameter values) have their own small bound and
// go out first, so a flood of images never holds back a parameter reply. Not thread-safe: the
// server guards each queue with its lock.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

namespace glassfuse::foxglove {

struct SendQueueLimits {
  size_t data_messages = 64;               // about 6 frames of every channel at 10 Hz
  size_t data_bytes = 16u << 20;           // 16 MiB: ~25 raw 640x480 16-bit images
  size_t control_messages = 256;
};

struct OutgoingMessage {
  std::shared_ptr<const std::string> bytes;
  bool binary = false;
};

class SendQueue {
 public:
  explicit SendQueue(SendQueueLimits limits = {}) : limits_(limits) {}

  // Returns how many messages this push dropped (oldest first) to stay within the limits; a single
  // data message above data_bytes is itself dropped.
  size_t push_data(std::shared_ptr<const std::string> frame);
  size_t push_control(std::string text);
  std::optional<OutgoingMessage> pop();  // control before data

  bool empty() const { return control_.empty() && data_.empty(); }
  size_t data_bytes() const { return data_bytes_; }
  uint64_t dropped() const { return dropped_; }

 private:
  SendQueueLimits limits_;
  std::deque<std::shared_ptr<const std::string>> data_;
  std::deque<std::string> control_;
  size_t data_bytes_ = 0;
  uint64_t dropped_ = 0;
};

}  // namespace glassfuse::foxglove
