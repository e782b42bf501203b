#include "glassfuse/dds_tools/fused_recorder.hpp"

#include <atomic>
#include <mutex>
#include <thread>

#include "FusedDepthPubSubTypes.h"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/io/dataset.hpp"

namespace glassfuse::dds_tools {

struct FusedRecorder::Impl {
  Impl(dds::Participant& participant, const std::string& topic, const std::string& dir, bool reliable)
      : writer(dir) {
    reader = std::make_unique<dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>>(
        participant, topic, reliable ? "fused_reader_reliable" : "fused_reader",
        [this](msg::FusedDepth&& fused) { on_fused(fused); });
  }

  void on_fused(const msg::FusedDepth& fused) {
    std::lock_guard<std::mutex> lock(mutex);
    if (closed) return;
    std::string reason;
    if (!msg_conversion::read_fused_depth(fused, depth_mm, mask, reason)) {
      ++refused;
      return;
    }
    writer.add(static_cast<int>(fused.header().seq()), msg_conversion::to_nanoseconds(fused.header().stamp()), depth_mm,
               mask, static_cast<int>(fused.detections().size()), fused.processing_us());
    ++recorded;
  }

  void close() {
    reader.reset();  // no callback after this
    std::lock_guard<std::mutex> lock(mutex);
    if (!closed) writer.close();
    closed = true;
  }

  mutable std::mutex mutex;
  io::ResultWriter writer;
  cv::Mat depth_mm, mask;
  size_t recorded = 0, refused = 0;
  bool closed = false;
  std::unique_ptr<dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType>> reader;
};

FusedRecorder::FusedRecorder(dds::Participant& participant, const std::string& topic, const std::string& dir,
                             bool reliable)
    : impl_(std::make_unique<Impl>(participant, topic, dir, reliable)) {}

FusedRecorder::~FusedRecorder() { impl_->close(); }

size_t FusedRecorder::recorded() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->recorded;
}

size_t FusedRecorder::refused() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->refused;
}

bool FusedRecorder::wait_for_publisher(std::chrono::milliseconds timeout) const {
  return impl_->reader && impl_->reader->wait_for_writers(1, timeout);
}

bool FusedRecorder::wait_for(size_t count, std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (recorded() < count) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void FusedRecorder::close() { impl_->close(); }

}  // namespace glassfuse::dds_tools
