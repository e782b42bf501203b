#pragma once
// How a glassfuse participant reaches its peers. Kept apart from the algorithm library.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

namespace glassfuse::dds {

enum class TransportMode {
  kProfile,    // exactly what the participant profile in the QoS file says (default: SHM + UDPv4)
  kLocalhost,  // shared memory + UDPv4 bound to 127.0.0.1, unicast discovery on 127.0.0.1 only
  kShmOnly,    // shared memory only (one host); for transport measurements
  kUdpLoopbackOnly,  // UDPv4 on 127.0.0.1 only; for transport measurements
};

// A lossy radio link for tests and link measurements, through Fast DDS's fault-injecting UDP
// transport (test_UDPv4TransportDescriptor; UDP-only participants, TransportMode::kUdpLoopbackOnly).
// Of the RTPS messages this participant sends to the affected peer, those carrying a DATA
// (user data; discovery's own DATA is spared, as Fast DDS spares it), a DATA_FRAG, a HEARTBEAT or
// an ACKNACK are dropped at these rates, deterministically (every n-th, as Fast DDS's own
// percentages count). The rates are applied in the transport's filter hooks rather than its
// percentage fields, because those hit every destination: the drone's own subscribers too.
struct LinkFaults {
  uint8_t drop_data_percent = 0;
  uint8_t drop_data_frag_percent = 0;
  uint8_t drop_heartbeat_percent = 0;
  uint8_t drop_acknack_percent = 0;
  // One-way delay: a datagram to the peer sent after a pause of 5 ms or more waits this long
  // first, so each burst (a frame's fragments, a heartbeat, a repair) arrives this much later. Not
  // a queue model: datagrams within a burst are not delayed again.
  int delay_ms = 0;
  // The participant id (TransportOptions::participant_id) of the peer across the link; datagrams to
  // other peers pass untouched. -1: every destination. Keep faulty participants and their peers at
  // ids 0-3: the test transport ignores maxInitialPeersRange and probes only those in discovery.
  int peer_participant_id = -1;
  bool any() const {
    return drop_data_percent || drop_data_frag_percent || drop_heartbeat_percent || drop_acknack_percent || delay_ms > 0;
  }
};

// What a participant's UDP transport received (TransportOptions::udp_traffic): which transport a
// stream really took, for tests and measurements. Every datagram delivered, discovery and
// heartbeats included. (Not what it sent: Fast DDS hands the transport shared-memory destinations
// too, so a count there would not say what left by UDP.)
struct UdpTraffic {
  std::atomic<uint64_t> datagrams_received{0}, bytes_received{0};
};

// The flow controller a participant gets when TransportOptions::remote_max_bytes_per_s > 0.
inline constexpr const char* kRemoteFlowController = "glassfuse_remote_link";

// DDS-Security (docs/security.md): an enclave's files, in the roles Fast DDS's builtin plugins
// (PKI-DH, Access-Permissions, AES-GCM-GMAC) take them. All empty: a participant without security.
// glassfuse_security makes and checks them (security/keystore.hpp, security/security_config.hpp).
struct SecurityFiles {
  std::string identity_ca, certificate, private_key, permissions_ca, governance, permissions;
  bool enabled() const { return !certificate.empty(); }
};

struct TransportOptions {
  int domain_id = 0;
  std::string qos_file;  // empty: the shipped config/qos.xml
  std::string participant_profile = "glassfuse_participant";
  TransportMode mode = TransportMode::kProfile;
  std::string name = "glassfuse";
  // A flow controller named kRemoteFlowController capping writers that use it at this many bytes/s
  // (in 100 ms periods); 0 = none is created.
  int64_t remote_max_bytes_per_s = 0;
  LinkFaults faults;
  int participant_id = -1;  // fixed RTPS participant id (fixes its ports); -1 = the first free one
  // Set: the UDP transport counts what it receives into it (kLocalhost and kUdpLoopbackOnly only, as they build the
  // transports in code; a DdsError otherwise).
  std::shared_ptr<UdpTraffic> udp_traffic;
  SecurityFiles security;
};

// Sizes that let one 640x480 16-bit frame (614,400 B) and several in flight pass without loss
// (measured: the 512 KiB default segment loses 96 % of best-effort frames at 10 Hz).
inline constexpr unsigned kShmSegmentBytes = 16u * 1024u * 1024u;
inline constexpr unsigned kUdpSocketBufferBytes = 4u * 1024u * 1024u;  // the kernel's rmem_max here

// The shipped QoS file (config/qos.xml of the source tree this binary was built from).
std::string default_qos_file();

// Loads a Fast DDS XML profile file once per process; throws DdsError naming the file if it fails.
void load_qos_file(const std::string& path);

}  // namespace glassfuse::dds
