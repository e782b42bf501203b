// The node over a lossy ground link, with Fast DDS's own fault injection (link_rig.hpp): the
// compressed reliable stream still reaches the ground station, the node never drops a frame, the
// drone's own subscriber (the clean side of the same UDP transport) loses nothing, and the loss the
// ground station counts from sequence numbers is exact. Intraprocess delivery is off, so every sample crosses a transport.
#include <gtest/gtest.h>

#include <filesystem>

#include "glassfuse/components/glass_fusion_component.hpp"
#include "link_rig.hpp"
#include "support/intraprocess.hpp"
#include "support/test_keystore.hpp"

namespace glassfuse::link {
namespace {

// Under ASan the pipeline runs several times slower: the latency bound and "the node dropped
// nothing" (a frame superseded because the worker was slow) are then the sanitizer's, not the
// link's, so those two are only checked in the plain build; the counts are checked in both.
#if defined(GLASSFUSE_ASAN)
constexpr bool kTimingChecked = false;
#else
constexpr bool kTimingChecked = true;
#endif

struct Outcome {
  size_t published_remote = 0, received = 0, onboard = 0;
  double p50_ms = 0, p99_ms = 0;
  dds_tools::SeqGapTotals loss;
  DiagnosticsSnapshot node;
  std::set<uint64_t> seqs;
};

// `keystore` non-empty: every participant secured (node onboard, sensors, navigation onboard,
// ground station ground); `max_bytes_per_s` > 0 caps the compressed stream (remote.max_bytes_per_s).
Outcome fly(int domain, Stream stream, int loss_percent, int delay_ms, int frames, const std::string& keystore = "",
            int64_t max_bytes_per_s = 0) {
  static const SensorFrames sensor = glass_frames(10);
  GlassFusionOptions options;
  options.transport = node_transport(domain, loss_percent, delay_ms, keystore);
  options.overrides.push_back({"preset", ParameterValue(std::string("preset1"))});
  if (max_bytes_per_s > 0) options.overrides.push_back({"remote.max_bytes_per_s", ParameterValue(max_bytes_per_s)});
  GlassFusionComponent node(options);
  Onboard onboard(domain, keystore);
  Ground ground(domain, stream, loss_percent, delay_ms, keystore);
  // A secured match waits for the handshakes, over the lossy link too.
  const auto match_wait = keystore.empty() ? 10s : 30s;
  EXPECT_TRUE(onboard.wait_matched(match_wait)) << "onboard peers did not match";
  EXPECT_TRUE(ground.wait_matched(match_wait)) << "ground station did not match";
  std::this_thread::sleep_for(500ms);  // both directions of every match, through the lossy discovery
  // Warm-up, not counted: the first frames size every buffer (the pipeline's first frame on a busy
  // machine can take longer than a period, which would count as the node's drop, not the link's).
  onboard.stream(sensor, 5, 10.0, 1);
  std::this_thread::sleep_for(1s);
  const DiagnosticsSnapshot before = node.diagnostics();
  const size_t warm_received = ground.received(), warm_onboard = onboard.navigation_received();
  const size_t warm_latencies = ground.latencies_ms().size();
  const dds_tools::SeqGapTotals warm_loss = ground.loss();
  onboard.stream(sensor, frames, 10.0, 6);
  // Bounded wait for the repairs of the last frames.
  const auto until = Clock::now() + 3s;
  while (ground.received() < warm_received + static_cast<size_t>(frames) && Clock::now() < until) {
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(200ms);
  Outcome out;
  out.node = node.diagnostics();
  out.node.frames_in -= before.frames_in;
  out.node.frames_out -= before.frames_out;
  for (auto& [reason, count] : out.node.dropped) count -= before.dropped.count(reason) ? before.dropped.at(reason) : 0;
  out.published_remote = out.node.remote_out - before.remote_out;
  out.received = ground.received() - warm_received;
  out.onboard = onboard.navigation_received() - warm_onboard;
  auto latencies = ground.latencies_ms();
  latencies.erase(latencies.begin(), latencies.begin() + static_cast<std::ptrdiff_t>(warm_latencies));
  out.p50_ms = quantile(latencies, 0.5);
  out.p99_ms = quantile(latencies, 0.99);
  out.loss = ground.loss();
  out.loss.received -= warm_loss.received;
  out.loss.missing -= warm_loss.missing;
  for (uint64_t seq : ground.seqs()) {
    if (seq >= 6) out.seqs.insert(seq);
  }
  std::string dropped;
  for (const auto& [reason, count] : out.node.dropped) dropped += " " + reason + "=" + std::to_string(count);
  std::printf("[link]%s %d %% loss, %d ms delay, %s: %zu of %d frames, p50 %.1f ms, p99 %.1f ms, onboard %zu, %s; node "
              "dropped [%s ]\n",
              keystore.empty() ? "" : " secured,", loss_percent, delay_ms, stream_name(stream), out.received, frames, out.p50_ms, out.p99_ms, out.onboard,
              dds_tools::describe_loss(out.loss).c_str(), dropped.c_str());
  return out;
}

uint64_t dropped_total(const DiagnosticsSnapshot& d) {
  uint64_t n = 0;
  for (const auto& [reason, count] : d.dropped) n += count;
  return n;
}

TEST(LossyLink, CompressedReliableDeliversAtLeast95PercentAt10PercentLossAnd20msDelay) {
  constexpr int kFrames = 50;
  const Outcome o = fly(171, Stream::kCompressed, 10, 20, kFrames);
  EXPECT_EQ(o.node.frames_in, static_cast<uint64_t>(kFrames));
  if (kTimingChecked) {
    EXPECT_EQ(dropped_total(o.node), 0u) << "the node dropped frames";
    EXPECT_EQ(o.onboard, static_cast<size_t>(kFrames)) << "the drone's own link must stay lossless";
    EXPECT_EQ(o.published_remote, static_cast<size_t>(kFrames));
    EXPECT_LT(o.p99_ms, 300.0);
  }
  EXPECT_EQ(o.onboard, static_cast<size_t>(o.node.frames_out)) << "every frame the node sent reached the drone";
  EXPECT_GE(o.received, o.published_remote * 95 / 100);
  // Exact loss: what the sequence numbers say is what did not arrive between the first and last.
  EXPECT_EQ(o.loss.received, o.received);
  EXPECT_EQ(o.loss.duplicates, 0u);
}

// The same radio under DDS-Security (issue 26's target: a ground station over 20 Mbit/s with 10 %
// loss still gets >= 95 % of the frames): encryption of the stream and of its repairs costs no frame.
TEST(LossyLink, SecuredCompressedDeliversAtLeast95PercentAt10PercentLossAnd20Mbits) {
  constexpr int kFrames = 50;
  const std::string keystore =
      test::make_test_keystore(::testing::TempDir(), "glassfuse_link_keystore", test::node_sensors_ground());
  const Outcome o = fly(175, Stream::kCompressed, 10, 20, kFrames, keystore, 20'000'000 / 8);
  std::filesystem::remove_all(keystore);
  EXPECT_EQ(o.node.frames_in, static_cast<uint64_t>(kFrames));
  if (kTimingChecked) {
    EXPECT_EQ(dropped_total(o.node), 0u) << "the node dropped frames";
    EXPECT_EQ(o.published_remote, static_cast<size_t>(kFrames));
  }
  EXPECT_EQ(o.onboard, static_cast<size_t>(o.node.frames_out)) << "every frame the node sent reached the drone";
  EXPECT_GE(o.received, o.published_remote * 95 / 100);
  EXPECT_EQ(o.loss.received, o.received);
}

TEST(LossyLink, At30PercentLossTheNodeStillDropsNothingAndTheLossIsCountedExactly) {
  constexpr int kFrames = 40;
  const Outcome o = fly(172, Stream::kCompressed, 30, 20, kFrames);
  if (kTimingChecked) {
    EXPECT_EQ(dropped_total(o.node), 0u) << "the node dropped frames";
  }
  EXPECT_EQ(o.loss.received, o.received);
  if (!o.seqs.empty()) {
    // Every input seq is one publish_seq here (every_nth 1, no node drop): the gap count from the
    // compressed stream's own numbering must equal the holes in the input seqs that arrived.
    const uint64_t span = *o.seqs.rbegin() - *o.seqs.begin() + 1;
    EXPECT_EQ(o.loss.missing, span - o.seqs.size());
  }
  EXPECT_GE(o.received, static_cast<size_t>(kFrames / 2)) << "reliable repair should carry most frames";
}

// Best effort over the same 10 % link: what the compressed reliable stream is measured against.
// Nothing is asserted about delivery (it is bad by nature); the loss count must still be exact.
TEST(LossyLink, RawBestEffortLossIsCountedExactly) {
  constexpr int kFrames = 30;
  const Outcome o = fly(173, Stream::kRawBestEffort, 10, 20, kFrames);
  if (kTimingChecked) {
    EXPECT_EQ(dropped_total(o.node), 0u);
  }
  if (!o.seqs.empty()) {
    const uint64_t span = *o.seqs.rbegin() - *o.seqs.begin() + 1;
    EXPECT_EQ(o.loss.missing, span - o.seqs.size());
  }
  EXPECT_LT(o.received, static_cast<size_t>(kFrames)) << "10 % fragment loss without repair must lose frames";
}

}  // namespace
}  // namespace glassfuse::link

int main(int argc, char** argv) {
  glassfuse::test::switch_off_intraprocess_delivery();
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
