#pragma once
// How a glassfuse participant reaches its peers. Kept apart from the algorithm library.
#include <string>

namespace glassfuse::dds {

enum class TransportMode {
  kProfile,    // exactly what the participant profile in the QoS file says (default: SHM + UDPv4)
  kLocalhost,  // shared memory + UDPv4 bound to 127.0.0.1, unicast discovery on 127.0.0.1 only
  kShmOnly,    // shared memory only (one host); for transport measurements
  kUdpLoopbackOnly,  // UDPv4 on 127.0.0.1 only; for transport measurements
};

struct TransportOptions {
  int domain_id = 0;
  std::string qos_file;  // empty: the shipped config/qos.xml
  std::string participant_profile = "glassfuse_participant";
  TransportMode mode = TransportMode::kProfile;
  std::string name = "glassfuse";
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
