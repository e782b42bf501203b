#pragma once
// A typed DataReader made from a QoS profile. Samples are handed to a callback on the middleware's
// listener thread: keep the callback short (copy or move the sample out, wake a worker).
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include "glassfuse/dds/participant.hpp"

namespace glassfuse::dds {

template <class Message, class PubSubType>
class Reader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(Message&&)>;
  // Also given the sending writer's GUID, to tell two publishers (or a restarted one) apart, and
  // the sample's RTPS sequence number: a DataWriter numbers its samples 1, 2, 3, ... (RTPS 2.2,
  // 8.3.5.4), so the first one a reader receives tells how many were written before it joined.
  using SourcedCallback = std::function<void(Message&&, const std::string& writer_guid, uint64_t writer_seq)>;

  Reader(Participant& participant, const std::string& topic_name, const std::string& profile,
         Callback on_message, std::function<void()> on_deadline_missed = {})
      : participant_(participant),
        on_message_(std::move(on_message)),
        on_deadline_missed_(std::move(on_deadline_missed)) {
    create(topic_name, profile);
  }
  Reader(Participant& participant, const std::string& topic_name, const std::string& profile,
         SourcedCallback on_message)
      : participant_(participant), on_sourced_(std::move(on_message)) {
    create(topic_name, profile);
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matched() const { return matched_.load(); }
  unsigned long long lost() const { return lost_.load(); }  // samples the middleware reports lost
  unsigned long long rejected() const { return rejected_.load(); }  // refused for lack of resources
  // The writer's source_timestamp (wall clock, ns) of the sample being handed to the callback: its
  // DataWriter's write() time, to measure publish -> receipt on one machine's clock. Listener
  // thread only, from within the callback.
  int64_t source_timestamp_ns() const { return source_timestamp_ns_; }

  bool wait_for_writers(int count, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (matched_.load() < count) {
      if (std::chrono::steady_clock::now() >= until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

 private:
  void create(const std::string& topic_name, const std::string& profile) {
    auto* topic = participant_.template topic<PubSubType>(topic_name);
    reader_ = participant_.subscriber()->create_datareader(topic, participant_.reader_qos(profile), this,
                                                           eprosima::fastdds::dds::StatusMask::all());
    if (reader_ == nullptr) throw DdsError("cannot create reader on '" + topic_name + "' with profile '" + profile + "'" +
                                         participant_.refusal_hint());
  }
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      source_timestamp_ns_ = static_cast<int64_t>(info.source_timestamp.seconds()) * 1000000000LL +
                             static_cast<int64_t>(info.source_timestamp.nanosec());
      if (on_message_) on_message_(std::move(scratch_));
      if (on_sourced_) {
        std::ostringstream guid;
        guid << info.sample_identity.writer_guid();
        on_sourced_(std::move(scratch_), guid.str(), info.sample_identity.sequence_number().to64long());
      }
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matched_.store(status.current_count);
  }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    if (on_deadline_missed_) on_deadline_missed_();
  }
  void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override {
    lost_.store(static_cast<unsigned long long>(status.total_count));
  }
  void on_sample_rejected(eprosima::fastdds::dds::DataReader*,
                          const eprosima::fastdds::dds::SampleRejectedStatus& status) override {
    rejected_.store(static_cast<unsigned long long>(status.total_count));
  }

  Participant& participant_;
  Callback on_message_;
  SourcedCallback on_sourced_;
  std::function<void()> on_deadline_missed_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  Message scratch_;
  int64_t source_timestamp_ns_ = 0;  // listener thread only
  std::atomic<int> matched_{0};
  std::atomic<unsigned long long> lost_{0};
  std::atomic<unsigned long long> rejected_{0};
};

}  // namespace glassfuse::dds
