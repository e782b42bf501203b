#pragma once
// Helpers for DDS tests: loopback-only participants, and a receiver with bounded waits.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "glassfuse/dds/participant.hpp"

namespace glassfuse::test {

inline dds::TransportOptions loopback_options(int domain_id, dds::TransportMode mode = dds::TransportMode::kLocalhost) {
  dds::TransportOptions options;
  options.domain_id = domain_id;
  options.mode = mode;
  options.name = "glassfuse_test";
  return options;
}

template <class Message>
class Inbox {
 public:
  void push(Message&& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    messages_.push_back(std::move(message));
    arrival_.push_back(std::chrono::system_clock::now());
    changed_.notify_all();
  }
  // Waits until `count` messages arrived or `timeout` passed; returns how many arrived.
  size_t wait_for(size_t count, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return messages_.size() >= count; });
    return messages_.size();
  }
  std::vector<Message> messages() {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  std::vector<std::chrono::system_clock::time_point> arrivals() {
    std::lock_guard<std::mutex> lock(mutex_);
    return arrival_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Message> messages_;
  std::vector<std::chrono::system_clock::time_point> arrival_;
};

}  // namespace glassfuse::test
