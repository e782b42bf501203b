#pragma once
// The fault-injecting UDP transport behind TransportOptions::faults (transport_options.hpp).
#include <fastdds/rtps/transport/SocketTransportDescriptor.h>

#include <memory>

#include "glassfuse/dds/transport_options.hpp"

namespace glassfuse::dds {

std::shared_ptr<eprosima::fastdds::rtps::SocketTransportDescriptor> faulty_udp_transport(const LinkFaults& faults,
                                                                                         int domain_id);

}  // namespace glassfuse::dds
