#include "glassfuse/dds_tools/fused_subscription.hpp"

#include <cstdio>

#include "CompressedFusedDepthPubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "glassfuse/components/compressed_conversion.hpp"
#include "glassfuse/dds/reader.hpp"

namespace glassfuse::dds_tools {

struct FusedSubscription::Impl {
  using RawReader = dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>;
  using CompressedReader = dds::Reader<msg::CompressedFusedDepth, msg::CompressedFusedDepthPubSubType>;

  Impl(dds::Participant& participant, const FusedSubscriptionOptions& options, Callback on_frame)
      : callback(std::move(on_frame)) {
    if (options.compressed) {
      compressed = std::make_unique<CompressedReader>(participant, options.topic, "fused_compressed_reader",
                                                      [this](msg::CompressedFusedDepth&& m, const std::string& guid) { on_compressed(m, guid); });
    } else {
      raw = std::make_unique<RawReader>(participant, options.topic,
                                        options.reliable ? "fused_reader_reliable" : "fused_reader",
                                        [this](msg::FusedDepth&& m, const std::string& guid) { on_raw(std::move(m), guid); });
    }
  }

  void count(uint64_t seq) {
    std::lock_guard<std::mutex> lock(mutex);
    gaps.add(seq);
  }

  void on_raw(msg::FusedDepth&& m, const std::string& guid) {
    count(m.header().seq());
    const size_t bytes = m.depth().size() + m.glass_mask().size();
    if (callback) callback(std::move(m), bytes, guid);
  }

  void on_compressed(const msg::CompressedFusedDepth& m, const std::string& guid) {
    count(m.publish_seq());
    std::string reason;
    msg::FusedDepth fused;
    if (!decompressor.decompress(m, fused, reason)) {
      std::lock_guard<std::mutex> lock(mutex);
      if (undecodable++ == 0) std::fprintf(stderr, "compressed frame seq %llu refused: %s\n",
                                           static_cast<unsigned long long>(m.header().seq()), reason.c_str());
      return;
    }
    if (callback) callback(std::move(fused), m.depth().size() + m.glass_mask().size(), guid);
  }

  Callback callback;
  msg_conversion::FusedDecompressor decompressor;  // listener thread only
  mutable std::mutex mutex;
  SeqGapCounter gaps;
  size_t undecodable = 0;
  // Last: destroyed first, so no callback runs into the members above.
  std::unique_ptr<RawReader> raw;
  std::unique_ptr<CompressedReader> compressed;
};

FusedSubscription::FusedSubscription(dds::Participant& participant, const FusedSubscriptionOptions& options,
                                     Callback on_frame)
    : impl_(std::make_unique<Impl>(participant, options, std::move(on_frame))) {}

FusedSubscription::~FusedSubscription() = default;

SeqGapTotals FusedSubscription::loss() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->gaps.totals();
}

SeqGapCounter::Interval FusedSubscription::take_loss_interval() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->gaps.take_interval();
}

size_t FusedSubscription::undecodable() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->undecodable;
}

bool FusedSubscription::wait_for_publisher(std::chrono::milliseconds timeout) const {
  return impl_->raw ? impl_->raw->wait_for_writers(1, timeout) : impl_->compressed->wait_for_writers(1, timeout);
}

}  // namespace glassfuse::dds_tools
