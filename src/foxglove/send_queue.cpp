#include "glassfuse/foxglove/send_queue.hpp"

namespace glassfuse::foxglove {

size_t SendQueue::push_data(std::shared_ptr<const std::string> frame) {
  size_t dropped = 0;
  if (frame->size() > limits_.data_bytes) {
    ++dropped_;
    return 1;
  }
  data_bytes_ += frame->size();
  data_.push_back(std::move(frame));
  while (data_.size() > limits_.data_messages || data_bytes_ > limits_.data_bytes) {
    data_bytes_ -= data_.front()->size();
    data_.pop_front();
    ++dropped;
  }
  dropped_ += dropped;
  return dropped;
}

size_t SendQueue::push_control(std::string text) {
  control_.push_back(std::move(text));
  size_t dropped = 0;
  while (control_.size() > limits_.control_messages) {
    control_.pop_front();
    ++dropped;
  }
  dropped_ += dropped;
  return dropped;
}

std::optional<OutgoingMessage> SendQueue::pop() {
  if (!control_.empty()) {
    OutgoingMessage m{std::make_shared<const std::string>(std::move(control_.front())), false};
    control_.pop_front();
    return m;
  }
  if (!data_.empty()) {
    OutgoingMessage m{std::move(data_.front()), true};
    data_.pop_front();
    data_bytes_ -= m.bytes->size();
    return m;
  }
  return std::nullopt;
}

}  // namespace glassfuse::foxglove
