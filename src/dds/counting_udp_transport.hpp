#pragma once
// The byte-counting UDP transport behind TransportOptions::udp_traffic (transport_options.hpp).
#include <fastdds/rtps/transport/SocketTransportDescriptor.h>
#include <fastdds/rtps/transport/TransportDescriptorInterface.h>

#include <memory>

#include "glassfuse/dds/transport_options.hpp"

namespace glassfuse::dds {

// `udp` itself, wrapped so that every datagram it receives is counted into `traffic`.
std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> counting_udp_transport(
    std::shared_ptr<eprosima::fastdds::rtps::SocketTransportDescriptor> udp, std::shared_ptr<UdpTraffic> traffic);

}  // namespace glassfuse::dds
