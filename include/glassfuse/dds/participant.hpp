#pragma once
// A DomainParticipant with one publisher and one subscriber, from which typed writers and readers
// are made by QoS profile name. Owns every entity it creates; destroy readers/writers first.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "glassfuse/dds/error.hpp"
#include "glassfuse/dds/transport_options.hpp"

namespace glassfuse::dds {

class Participant {
 public:
  explicit Participant(const TransportOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic of that name, created (and its type registered) on first use.
  template <class PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& name) {
    eprosima::fastdds::dds::TypeSupport type(new PubSubType());
    return topic_for(name, type);
  }

  eprosima::fastdds::dds::DataWriterQos writer_qos(const std::string& profile) const;
  eprosima::fastdds::dds::DataReaderQos reader_qos(const std::string& profile) const;

  eprosima::fastdds::dds::DomainParticipant* raw() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  const TransportOptions& options() const { return options_; }
  // For an entity Fast DDS would not create: under DDS-Security, the likely reason ("" otherwise).
  std::string refusal_hint() const {
    return options_.security.enabled() ? " (DDS-Security: the enclave's permissions do not grant this topic; "
                                         "glassfuse security list-enclaves shows its role)"
                                       : "";
  }

 private:
  eprosima::fastdds::dds::Topic* topic_for(const std::string& name,
                                           eprosima::fastdds::dds::TypeSupport& type);

  TransportOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace glassfuse::dds
