#pragma once
// A drone and its ground station over a lossy radio, on one machine, all on UDP 127.0.0.1: the
// onboard side (sensor writers and a navigation subscriber) reaches the node losslessly; the
// ground station reaches it through Fast DDS's fault-injecting transport
// (test_UDPv4TransportDescriptor, dds::LinkFaults): what the node sends to the ground station loses
// a share of its DATA, DATA_FRAG and HEARTBEAT messages, what the ground station sends back the
// same share of its ACKNACKs, and both delay each burst. (Shared memory on the drone is not
// possible here: Fast DDS 2.9's test transport asserts on shared-memory destinations.)
// Used by the CTest fault tests (test_lossy_link) and by bench_link (the docs/qos.md table).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "DepthFramePubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "RangePubSubTypes.h"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/dds_tools/fused_subscription.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/security/keystore.hpp"
#include "glassfuse/sim/simulator.hpp"

namespace glassfuse::link {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

enum class Stream { kRawBestEffort, kRawReliable, kCompressed };

inline const char* stream_name(Stream s) {
  switch (s) {
    case Stream::kRawBestEffort: return "raw best effort";
    case Stream::kRawReliable: return "raw reliable";
    default: return "compressed reliable";
  }
}

// Fixed participant ids: the faults aim at the peers' ports, and Fast DDS 2.9's test transport
// probes only ids 0-3 in discovery (it ignores maxInitialPeersRange), so all three stay below 4.
// Under DDS-Security the drone's navigation subscriber is a participant of its own (id 3): no role
// both writes the sensors' topics and reads the fused one.
inline constexpr int kOnboardParticipantId = 0, kNodeParticipantId = 1, kGroundParticipantId = 2,
                     kNavigationParticipantId = 3;

// `keystore` non-empty: the participant is that keystore's `enclave` (docs/security.md).
inline dds::TransportOptions transport(int domain, const char* name, int participant_id = -1,
                                       const std::string& keystore = "", const char* enclave = "") {
  dds::TransportOptions t;
  t.domain_id = domain;
  t.mode = dds::TransportMode::kUdpLoopbackOnly;
  t.name = name;
  t.participant_id = participant_id;
  if (!keystore.empty()) t.security = security::enclave_files(keystore, enclave);
  return t;
}

// The node's side of the radio: what it sends over UDP is lost / delayed.
inline dds::LinkFaults node_faults(int loss_percent, int delay_ms) {
  dds::LinkFaults f;
  f.drop_data_percent = f.drop_data_frag_percent = f.drop_heartbeat_percent = static_cast<uint8_t>(loss_percent);
  f.delay_ms = delay_ms;
  f.peer_participant_id = kGroundParticipantId;
  return f;
}

// The ground station's side: its acknowledgements are lost / delayed.
inline dds::LinkFaults ground_faults(int loss_percent, int delay_ms) {
  dds::LinkFaults f;
  f.drop_acknack_percent = static_cast<uint8_t>(loss_percent);
  f.delay_ms = delay_ms;
  f.peer_participant_id = kNodeParticipantId;
  return f;
}

// Frames of the suite's head-on clear pane (the speckle and its pane are detected), with sonar.
struct SensorFrames {
  std::vector<msg::DepthFrame> depth;
  std::vector<float> range_m;
};

// The node's transport: the node's side of the link's faults, at its fixed participant id.
inline dds::TransportOptions node_transport(int domain, int loss_percent, int delay_ms, const std::string& keystore = "") {
  dds::TransportOptions t = transport(domain, "node", kNodeParticipantId, keystore, "/onboard");
  t.faults = node_faults(loss_percent, delay_ms);
  return t;
}

inline SensorFrames glass_frames(int count) {
  const sim::Scenario scenario = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/head_on_clear.yaml");
  const sim::Simulator simulator(scenario);
  const auto sonar = simulator.sonar();
  SensorFrames out;
  for (int i = 20; i < 20 + count; ++i) {
    const sim::SimulatedFrame f = simulator.render(i);
    msg::DepthFrame m;
    msg_conversion::fill_depth_frame(f.depth_mm, simulator.intrinsics(), 0, 0, "tof", m);
    out.depth.push_back(std::move(m));
    float range = 0;
    for (const auto& s : sonar) {
      if (s.stamp_ns <= f.stamp_ns) range = static_cast<float>(s.range_m);
    }
    out.range_m.push_back(range);
  }
  return out;
}

// The sensors and a navigation subscriber on the drone.
class Onboard {
 public:
  explicit Onboard(int domain, const std::string& keystore = "")
      : participant_(transport(domain, "onboard", kOnboardParticipantId, keystore, "/sensors")),
        navigation_participant_(keystore.empty() ? nullptr
                                                 : std::make_unique<dds::Participant>(transport(
                                                       domain, "navigation", kNavigationParticipantId, keystore, "/onboard"))),
        depth_(participant_, ComponentParameters{}.depth_topic, "depth_writer"),
        range_(participant_, ComponentParameters{}.range_topic, "range_writer"),
        navigation_(navigation_participant_ ? *navigation_participant_ : participant_, ComponentParameters{}.fused_topic,
                    "fused_reader", [this](msg::FusedDepth&&) { ++navigation_received_; }) {}

  bool wait_matched(std::chrono::milliseconds timeout) {
    return depth_.wait_for_readers(1, timeout) && range_.wait_for_readers(1, timeout) &&
           navigation_.wait_for_writers(1, timeout);
  }

  // Writes `count` frames at `rate_hz` (seq from `first_seq`), each after a sonar reading.
  void stream(const SensorFrames& frames, int count, double rate_hz, uint64_t first_seq) {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    auto next = Clock::now();
    msg::Range range;
    range.min_range(0.15f);
    range.max_range(6.45f);
    range.field_of_view(0.35f);
    for (int i = 0; i < count; ++i) {
      std::this_thread::sleep_until(next);
      next += period;
      const size_t k = static_cast<size_t>(i) % frames.depth.size();
      msg::DepthFrame& frame = const_cast<msg::DepthFrame&>(frames.depth[k]);
      const int64_t stamp = msg_conversion::wall_clock_ns();
      range.header().stamp(msg_conversion::to_time(stamp));
      range.range(frames.range_m[k]);
      range_.write(range);
      frame.header().stamp(msg_conversion::to_time(stamp));
      frame.header().seq(first_seq + static_cast<uint64_t>(i));
      depth_.write(frame);
    }
  }

  size_t navigation_received() const { return navigation_received_.load(); }

 private:
  dds::Participant participant_;
  std::unique_ptr<dds::Participant> navigation_participant_;  // secured runs only
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth_;
  dds::Writer<msg::Range, msg::RangePubSubType> range_;
  dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType> navigation_;
  std::atomic<size_t> navigation_received_{0};
};

// The ground station: one subscription over the lossy UDP link, latency per frame received.
class Ground {
 public:
  Ground(int domain, Stream stream, int loss_percent, int delay_ms, const std::string& keystore = "")
      : participant_(make_participant(domain, loss_percent, delay_ms, keystore)),
        subscription_(participant_,
                      {stream == Stream::kCompressed ? ComponentParameters{}.compressed_topic : ComponentParameters{}.fused_topic,
                       stream == Stream::kCompressed, stream == Stream::kRawReliable},
                      [this](msg::FusedDepth&& f, size_t bytes, const std::string&) {
                        const double ms = static_cast<double>(msg_conversion::wall_clock_ns() -
                                                              msg_conversion::to_nanoseconds(f.header().stamp())) * 1e-6;
                        std::lock_guard<std::mutex> lock(mutex_);
                        latencies_ms_.push_back(ms);
                        seqs_.insert(f.header().seq());
                        bytes_ += bytes;
                      }) {}

  bool wait_matched(std::chrono::milliseconds timeout) { return subscription_.wait_for_publisher(timeout); }

  size_t received() {
    std::lock_guard<std::mutex> lock(mutex_);
    return latencies_ms_.size();
  }
  std::vector<double> latencies_ms() {
    std::lock_guard<std::mutex> lock(mutex_);
    return latencies_ms_;
  }
  std::set<uint64_t> seqs() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seqs_;
  }
  size_t bytes() {
    std::lock_guard<std::mutex> lock(mutex_);
    return bytes_;
  }
  dds_tools::SeqGapTotals loss() const { return subscription_.loss(); }

 private:
  static dds::Participant make_participant(int domain, int loss_percent, int delay_ms, const std::string& keystore) {
    auto t = transport(domain, "ground", kGroundParticipantId, keystore, "/ground");
    t.faults = ground_faults(loss_percent, delay_ms);
    return dds::Participant(t);
  }

  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<double> latencies_ms_;
  std::set<uint64_t> seqs_;
  size_t bytes_ = 0;
  dds_tools::FusedSubscription subscription_;  // last: its callback uses the members above
};

inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace glassfuse::link
