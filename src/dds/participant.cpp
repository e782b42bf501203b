#include "glassfuse/dds/participant.hpp"

#include "glassfuse/dds/slow_start_warning.hpp"

#include "counting_udp_transport.hpp"
#include "link_faults.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <climits>
#include <filesystem>
#include <set>

namespace glassfuse::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

std::string default_qos_file() { return GLASSFUSE_DEFAULT_QOS_FILE; }

void load_qos_file(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(path) != 0) return;
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot load QoS profiles from '" + path + "' (missing file or invalid Fast DDS XML)");
  }
  loaded.insert(path);
}

namespace {

Locator_t loopback_locator() {
  Locator_t locator;
  IPLocator::setIPv4(locator, 127, 0, 0, 1);
  return locator;
}

std::shared_ptr<rtps::SharedMemTransportDescriptor> shm_transport() {
  auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
  shm->segment_size(kShmSegmentBytes);
  return shm;
}

std::shared_ptr<rtps::SocketTransportDescriptor> udp_descriptor(const LinkFaults& faults, int domain_id) {
  if (!faults.any()) return std::make_shared<rtps::UDPv4TransportDescriptor>();
  return faulty_udp_transport(faults, domain_id);
}

std::shared_ptr<rtps::SocketTransportDescriptor> loopback_udp_transport(const LinkFaults& faults, int domain_id) {
  auto udp = udp_descriptor(faults, domain_id);
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->sendBufferSize = kUdpSocketBufferBytes;
  udp->receiveBufferSize = kUdpSocketBufferBytes;
  // Unicast discovery probes participant ids 0..3 by default; a node, replay and tools run more.
  udp->maxInitialPeersRange = 32;
  return udp;
}

// Only this machine: no builtin transports, discovery by unicast to 127.0.0.1, so nothing is
// multicast and no socket is bound to an external interface.
void restrict_to_this_host(fdds::DomainParticipantQos& qos, const TransportOptions& options) {
  const TransportMode mode = options.mode;
  if (options.faults.any() && mode != TransportMode::kUdpLoopbackOnly) {
    // Fast DDS 2.9's test transport is also handed shared-memory destinations and asserts on them.
    throw DdsError("link faults need a UDP-only participant (TransportMode::kUdpLoopbackOnly)");
  }
  auto& transport = qos.transport();
  transport.use_builtin_transports = false;
  transport.user_transports.clear();
  if (mode != TransportMode::kUdpLoopbackOnly) transport.user_transports.push_back(shm_transport());
  if (mode != TransportMode::kShmOnly) {
    auto udp = loopback_udp_transport(options.faults, options.domain_id);
    if (options.udp_traffic) {
      transport.user_transports.push_back(counting_udp_transport(std::move(udp), options.udp_traffic));
    } else {
      transport.user_transports.push_back(std::move(udp));
    }
  }
  // SHM-only discovers over its own default SHM locators; otherwise discovery is unicast on lo.
  auto& builtin = qos.wire_protocol().builtin;
  builtin.initialPeersList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficMulticastLocatorList.clear();
  if (mode != TransportMode::kShmOnly) {
    builtin.initialPeersList.push_back(loopback_locator());
    builtin.metatrafficUnicastLocatorList.push_back(loopback_locator());
  }
}

// DDS-Security through Fast DDS's builtin plugins, configured by participant properties (Fast DDS
// docs, "Security"): authentication, access control and cryptography, each from the enclave's files.
void add_security(fdds::DomainParticipantQos& qos, const SecurityFiles& files) {
  auto& properties = qos.properties().properties();
  auto set = [&properties](const std::string& name, const std::string& value) { properties.emplace_back(name, value); };
  // Fast DDS takes file URIs only ("file://" + an absolute path; "file:PATH" is refused).
  auto uri = [](const std::string& path) { return "file://" + std::filesystem::absolute(path).string(); };
  const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set(pki + "identity_ca", uri(files.identity_ca));
  set(pki + "identity_certificate", uri(files.certificate));
  set(pki + "private_key", uri(files.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set(access + "permissions_ca", uri(files.permissions_ca));
  set(access + "governance", uri(files.governance));
  set(access + "permissions", uri(files.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

Participant::Participant(const TransportOptions& options) : options_(options) {
  if (options_.qos_file.empty()) options_.qos_file = default_qos_file();
  load_qos_file(options_.qos_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no participant profile '" + options_.participant_profile + "' in '" + options_.qos_file + "'");
  }
  qos.name(options_.name);
  if (options_.udp_traffic &&
      (options_.mode == TransportMode::kProfile || options_.mode == TransportMode::kShmOnly)) {
    throw DdsError("counting UDP traffic needs a participant with a loopback UDP transport (kLocalhost, kUdpLoopbackOnly)");
  }
  if (options_.mode != TransportMode::kProfile) {
    restrict_to_this_host(qos, options_);
  } else if (options_.faults.any()) {
    throw DdsError("link faults need a UDP-only participant (TransportMode::kUdpLoopbackOnly)");
  }
  if (options_.participant_id >= 0) qos.wire_protocol().participant_id = options_.participant_id;
  if (options_.security.enabled()) add_security(qos, options_.security);
  if (options_.remote_max_bytes_per_s > 0) {
    auto controller = std::make_shared<rtps::FlowControllerDescriptor>();
    controller->name = kRemoteFlowController;
    controller->period_ms = 100;
    // Per 100 ms period; at least one UDP datagram's worth, or nothing large would ever leave.
    controller->max_bytes_per_period =
        static_cast<int32_t>(std::min<int64_t>(std::max<int64_t>(options_.remote_max_bytes_per_s / 10, 65536), INT32_MAX));
    qos.flow_controllers().push_back(controller);
  }
  {
    const SlowStartWarning slow(kSlowParticipantStart,
                                slow_participant_start_message(options_.domain_id, kSlowParticipantStart));
    participant_ = factory->create_participant(options_.domain_id, qos);
  }
  if (participant_ == nullptr) {
    throw DdsError("cannot create a participant on domain " + std::to_string(options_.domain_id) +
                   (options_.security.enabled()
                        ? " (DDS-Security refused the enclave of " + options_.security.certificate +
                              ": Fast DDS's log above says which file; `glassfuse security check` too)"
                        : std::string()));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) throw DdsError("cannot create publisher/subscriber");
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic_for(const std::string& name, fdds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto found = topics_.find(name);
  if (found != topics_.end()) return found->second;
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register type " + type.get_type_name());
  }
  auto* topic = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create topic '" + name + "'");
  topics_.emplace(name, topic);
  return topic;
}

fdds::DataWriterQos Participant::writer_qos(const std::string& profile) const {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no data_writer profile '" + profile + "' in '" + options_.qos_file + "'");
  }
  return qos;
}

fdds::DataReaderQos Participant::reader_qos(const std::string& profile) const {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no data_reader profile '" + profile + "' in '" + options_.qos_file + "'");
  }
  return qos;
}

}  // namespace glassfuse::dds
