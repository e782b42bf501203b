#include "link_faults.hpp"

#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include <chrono>
#include <mutex>
#include <thread>

namespace glassfuse::dds {

namespace rtps = eprosima::fastdds::rtps;

namespace {

// What the message being sent carries. Fast DDS's test transport calls messages_filter_ (with the
// message) and then locator_filter_ (with its destination) on the sending thread, so the first
// notes the kinds here and the second decides.
struct Carried {
  bool data = false, data_frag = false, heartbeat = false, acknack = false;
};
thread_local Carried carried;

constexpr uint8_t kAckNack = 0x06, kHeartbeat = 0x07, kData = 0x15, kDataFrag = 0x16;

Carried parse(const eprosima::fastrtps::rtps::CDRMessage_t& message) {
  Carried c;
  const uint8_t* p = message.buffer;
  const uint32_t length = message.length;
  if (length < 20 || p[0] != 'R' || p[1] != 'T' || p[2] != 'P' || p[3] != 'S') return c;
  uint32_t pos = 20;  // header: protocol, version, vendor, GUID prefix
  while (pos + 4 <= length) {
    const uint8_t id = p[pos];
    const bool little = (p[pos + 1] & 0x01) != 0;
    const uint16_t size = little ? static_cast<uint16_t>(p[pos + 2] | (p[pos + 3] << 8))
                                 : static_cast<uint16_t>((p[pos + 2] << 8) | p[pos + 3]);
    const uint32_t body = pos + 4;
    if (id == kData && body + 12 <= length) {
      // writerId's kind octet: 0xc0 set = a builtin (discovery) writer, spared as Fast DDS spares it.
      c.data = c.data || (p[body + 11] & 0xc0) != 0xc0;
    }
    c.data_frag = c.data_frag || id == kDataFrag;
    c.heartbeat = c.heartbeat || id == kHeartbeat;
    c.acknack = c.acknack || id == kAckNack;
    if (size == 0) break;  // the last submessage runs to the end of the message
    pos = body + size;
  }
  return c;
}

// Every n-th, as Fast DDS's own percentages count.
bool hit(unsigned& accumulator, uint8_t percent) {
  accumulator += percent;
  if (accumulator < 100) return false;
  accumulator -= 100;
  return true;
}

struct FaultState {
  LinkFaults faults;
  uint32_t peer_ports[2] = {0, 0};  // its metatraffic and user-data unicast ports
  std::mutex mutex;
  unsigned data = 0, data_frag = 0, heartbeat = 0, acknack = 0;
  std::chrono::steady_clock::time_point last_send{};

  bool affects(const rtps::Locator& destination) const {
    return faults.peer_participant_id < 0 || destination.port == peer_ports[0] || destination.port == peer_ports[1];
  }

  // True = drop this datagram to `destination`.
  bool decide(const rtps::Locator& destination) {
    if (!affects(destination)) return false;
    std::lock_guard<std::mutex> lock(mutex);
    bool drop = false;
    if (carried.data) drop = hit(data, faults.drop_data_percent) || drop;
    if (carried.data_frag) drop = hit(data_frag, faults.drop_data_frag_percent) || drop;
    if (carried.heartbeat) drop = hit(heartbeat, faults.drop_heartbeat_percent) || drop;
    if (carried.acknack) drop = hit(acknack, faults.drop_acknack_percent) || drop;
    return drop;
  }

  // The delay, outside the lock: each sending thread waits on its own, as datagrams in flight do.
  void delay() {
    if (faults.delay_ms <= 0) return;
    bool wait = false;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const auto now = std::chrono::steady_clock::now();
      wait = now - last_send >= std::chrono::milliseconds(5);
      // A datagram right behind this one belongs to the same burst, which arrives in one piece.
      last_send = wait ? now + std::chrono::milliseconds(faults.delay_ms) : now;
    }
    if (wait) std::this_thread::sleep_for(std::chrono::milliseconds(faults.delay_ms));
  }
};

}  // namespace

std::shared_ptr<rtps::SocketTransportDescriptor> faulty_udp_transport(const LinkFaults& faults, int domain_id) {
  auto state = std::make_shared<FaultState>();
  state->faults = faults;
  if (faults.peer_participant_id >= 0) {
    // The RTPS well-known ports (PortParameters defaults): 7400 + 250 domain + 2 id + 10 / 11.
    const uint32_t base = 7400u + 250u * static_cast<uint32_t>(domain_id) + 2u * static_cast<uint32_t>(faults.peer_participant_id);
    state->peer_ports[0] = base + 10;
    state->peer_ports[1] = base + 11;
  }
  auto test = std::make_shared<rtps::test_UDPv4TransportDescriptor>();
  test->messages_filter_ = [](eprosima::fastrtps::rtps::CDRMessage_t& message) {
    carried = parse(message);
    return false;
  };
  test->locator_filter_ = [state](const rtps::Locator& destination) {
    if (state->decide(destination)) return true;
    if (state->affects(destination)) state->delay();
    return false;
  };
  return test;
}

}  // namespace glassfuse::dds
