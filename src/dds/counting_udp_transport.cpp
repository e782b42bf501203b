#include "counting_udp_transport.hpp"

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/network/SenderResource.h>

namespace glassfuse::dds {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorsIterator;
using eprosima::fastrtps::rtps::octet;
using eprosima::fastrtps::rtps::SenderResource;

namespace {

// Fast DDS's own chaining hook: the low-level UDP transport does all the work; we only count what
// it received.
class CountingUdpTransport : public rtps::ChainingTransport {
 public:
  CountingUdpTransport(const rtps::ChainingTransportDescriptor& descriptor, std::shared_ptr<UdpTraffic> traffic)
      : rtps::ChainingTransport(descriptor), traffic_(std::move(traffic)) {}

  rtps::TransportDescriptorInterface* get_configuration() override { return low_level_transport_->get_configuration(); }

  bool send(SenderResource* low_sender_resource, const octet* send_buffer, uint32_t send_buffer_size,
            LocatorsIterator* destination_locators_begin, LocatorsIterator* destination_locators_end,
            const std::chrono::steady_clock::time_point& timeout) override {
    // Not counted here: this is called with every destination of a message, shared-memory ones
    // too, and the UDP transport skips those. What arrived is exact, so only that is counted.
    return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                     destination_locators_end, timeout);
  }

  void receive(rtps::TransportReceiverInterface* next_receiver, const octet* receive_buffer,
               uint32_t receive_buffer_size, const Locator_t& local_locator, const Locator_t& remote_locator) override {
    traffic_->datagrams_received.fetch_add(1);
    traffic_->bytes_received.fetch_add(receive_buffer_size);
    next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator, remote_locator);
  }

 private:
  std::shared_ptr<UdpTraffic> traffic_;
};

class CountingUdpDescriptor : public rtps::ChainingTransportDescriptor {
 public:
  CountingUdpDescriptor(std::shared_ptr<rtps::TransportDescriptorInterface> udp, std::shared_ptr<UdpTraffic> traffic)
      : rtps::ChainingTransportDescriptor(std::move(udp)), traffic_(std::move(traffic)) {}
  rtps::TransportInterface* create_transport() const override { return new CountingUdpTransport(*this, traffic_); }

 private:
  std::shared_ptr<UdpTraffic> traffic_;
};

}  // namespace

std::shared_ptr<rtps::TransportDescriptorInterface> counting_udp_transport(
    std::shared_ptr<rtps::SocketTransportDescriptor> udp, std::shared_ptr<UdpTraffic> traffic) {
  return std::make_shared<CountingUdpDescriptor>(std::move(udp), std::move(traffic));
}

}  // namespace glassfuse::dds
