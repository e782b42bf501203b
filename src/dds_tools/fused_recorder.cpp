#include "glassfuse/dds_tools/fused_recorder.hpp"

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>

#include "FusedDepthPubSubTypes.h"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds_tools/fused_subscription.hpp"
#include "glassfuse/dds_tools/run_tracker.hpp"
#include "glassfuse/io/dataset.hpp"

namespace glassfuse::dds_tools {

struct FusedRecorder::Impl {
  Impl(dds::Participant& participant, const FusedSubscriptionOptions& source, const std::string& dir)
      : writer(dir, {"seq", "run", "writer"}), writer_thread([this] { write_loop(); }) {
    try {
      reader = std::make_unique<FusedSubscription>(
          participant, source,
          [this](msg::FusedDepth&& fused, size_t, const std::string& guid) { enqueue(std::move(fused), guid); });
    } catch (...) {
      close();  // the writer thread must not outlive a failed construction
      throw;
    }
  }

  // Listener thread: hand the message over and return; PNG encoding would stall the middleware.
  void enqueue(msg::FusedDepth&& fused, const std::string& guid) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (closing) return;
      queue.push_back({std::move(fused), guid});
    }
    wake.notify_one();
  }

  // Writer thread: convert and write each message in arrival order, until closed and drained.
  void write_loop() {
    cv::Mat depth_mm, mask;
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      wake.wait(lock, [this] { return closing || !queue.empty(); });
      if (queue.empty()) break;  // closing, and everything received is written
      Received received = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      const msg::FusedDepth& fused = received.message;
      std::string reason;
      const bool readable = msg_conversion::read_fused_depth(fused, depth_mm, mask, reason);
      bool written = false;
      if (readable) {
        try {
          // Rows are numbered here, never by seq: a restart or a second writer cannot overwrite a file.
          const uint64_t seq = fused.header().seq();
          const int64_t run = runs.run_of(seq, received.writer);
          writer.add(static_cast<int64_t>(writer.rows()), msg_conversion::to_nanoseconds(fused.header().stamp()),
                     depth_mm, mask, static_cast<int>(fused.detections().size()), fused.processing_us(),
                     {std::to_string(seq), std::to_string(run), received.writer});
          written = true;
        } catch (const std::exception& e) {
          // A full disk or a vanished folder: the frame is lost to I/O (not malformed), counted
          // apart with the reason, and the run's exit code says so.
          reason = e.what();
          std::fprintf(stderr, "record: frame not written: %s\n", e.what());
        }
      }
      lock.lock();
      runs_summary = runs.summary();
      if (written) {
        ++recorded;
      } else if (!readable) {
        ++refused;
      } else {
        ++not_written;
        not_written_reason = reason;
      }
    }
  }

  void close() {
    if (reader) final_loss = reader->loss();
    reader.reset();  // no callback after this
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (closed) return;
      closing = true;
    }
    wake.notify_one();
    writer_thread.join();
    writer.close();
    closed = true;
  }

  mutable std::mutex mutex;
  std::condition_variable wake;
  struct Received {
    msg::FusedDepth message;
    std::string writer;  // GUID of the DDS writer that sent it
  };
  std::deque<Received> queue;
  RunTracker runs;             // writer thread only
  std::string runs_summary = "0 runs";
  size_t recorded = 0, refused = 0, not_written = 0;
  std::string not_written_reason;  // the last I/O error
  bool closing = false, closed = false;
  io::ResultWriter writer;       // writer thread only, until close()
  std::thread writer_thread;
  std::unique_ptr<FusedSubscription> reader;
  SeqGapTotals final_loss;  // kept when the reader closes
};

FusedRecorder::FusedRecorder(dds::Participant& participant, const std::string& topic, const std::string& dir,
                             bool reliable, bool compressed)
    : FusedRecorder(participant, FusedSubscriptionOptions{topic, compressed, reliable}, dir) {}

FusedRecorder::FusedRecorder(dds::Participant& participant, const FusedSubscriptionOptions& source, const std::string& dir)
    : impl_(std::make_unique<Impl>(participant, source, dir)) {}

FusedRecorder::~FusedRecorder() { impl_->close(); }

size_t FusedRecorder::recorded() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->recorded;
}

size_t FusedRecorder::refused() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->refused;
}

size_t FusedRecorder::not_written() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->not_written;
}

std::string FusedRecorder::not_written_reason() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->not_written_reason;
}

bool FusedRecorder::wait_for_publisher(std::chrono::milliseconds timeout) const {
  return impl_->reader && impl_->reader->wait_for_publisher(timeout);
}

SeqGapTotals FusedRecorder::loss() const { return impl_->reader ? impl_->reader->loss() : impl_->final_loss; }

SeqGapCounter::Interval FusedRecorder::take_loss_interval() {
  return impl_->reader ? impl_->reader->take_loss_interval() : SeqGapCounter::Interval{};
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

std::string FusedRecorder::runs() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->runs_summary;
}

}  // namespace glassfuse::dds_tools
