#pragma once
// A typed DataWriter made from a QoS profile; counts its matched readers.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "glassfuse/dds/participant.hpp"

namespace glassfuse::dds {

template <class Message, class PubSubType>
class Writer : private eprosima::fastdds::dds::DataWriterListener {
 public:
  Writer(Participant& participant, const std::string& topic_name, const std::string& profile)
      : Writer(participant, topic_name, participant.writer_qos(profile), "profile '" + profile + "'") {}
  // With a QoS the caller adjusted (e.g. a flow controller); `what` names it in errors.
  Writer(Participant& participant, const std::string& topic_name, const eprosima::fastdds::dds::DataWriterQos& qos,
         const std::string& what)
      : participant_(participant) {
    auto* topic = participant.topic<PubSubType>(topic_name);
    writer_ = participant.publisher()->create_datawriter(topic, qos, this, eprosima::fastdds::dds::StatusMask::all());
    if (writer_ == nullptr) throw DdsError("cannot create writer on '" + topic_name + "' with " + what + participant.refusal_hint());
  }
  ~Writer() override {
    writer_->set_listener(nullptr);
    participant_.publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False when the middleware refused the sample (e.g. resources exhausted).
  bool write(const Message& message) { return writer_->write(const_cast<Message*>(&message)); }

  int matched() const { return matched_.load(); }

  // Waits up to `timeout` until every reliable reader has acknowledged every sample written (a
  // KEEP_LAST writer may otherwise replace one a slow reader has not yet taken). True if they did.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    const eprosima::fastrtps::Duration_t wait(static_cast<int32_t>(timeout.count() / 1000),
                                              static_cast<uint32_t>((timeout.count() % 1000) * 1000000));
    return writer_->wait_for_acknowledgments(wait) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  // Waits up to `timeout` for at least `count` matched readers.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (matched_.load() < count) {
      if (std::chrono::steady_clock::now() >= until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

 private:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    matched_.store(status.current_count);
  }

  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<int> matched_{0};
};

}  // namespace glassfuse::dds
