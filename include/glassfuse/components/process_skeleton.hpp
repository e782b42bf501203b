#pragma once
// The skeleton every DDS process of glassfuse is built on (the node, the mapper, the Foxglove bridge):
// four parts, each usable alone, so a process takes those that apply to it.
//
//   ProcessParticipant  the participant: the caller's (in-process composition) or an own one, made
//                       from TransportOptions (domain, --localhost, QoS file, DDS-Security).
//   Handoff<T>          a bounded hand-off that never blocks the producer: `capacity` slots, the
//                       oldest gives way when full (capacity 1: newest wins). Items are swapped in and
//                       out, so their buffers circulate and steady state allocates nothing. Not locked
//                       itself: its owner's mutex guards it.
//   ProcessServices     the service topics a process answers on: Diagnostics (header, seq and node
//                       filled in), and, with a parameter table, the ParameterService with its reply
//                       and event writers and its request reader.
//   ProcessWorker<In>   the worker thread: parameter requests first (so a set never lands in the middle
//                       of an input), then the newest input, then what is due (`after`), then
//                       Diagnostics every period. DDS listeners only offer() inputs and request()s.
//
// How a process uses it (the node and the mapper do exactly this):
//   participant = ProcessParticipant(options.participant, transport);
//   ...the process's own writers...
//   services = ProcessServices(*participant, fqn, {diagnostics, request, reply, events topics}, table);
//   worker = ProcessWorker<msg::FusedDepth>(hooks);            // hooks call services->serve(), ...
//   services->listen([&](msg::ParameterRequest&& r) { worker->request(std::move(r)); });
//   ...the process's readers, whose callbacks call worker->offer(sample) and count what it returns...
//   ~: readers first, then worker->stop(), then the writers (members declared in that order).
//
// The Foxglove bridge (src/dds_tools/foxglove_bridge.cpp), a ground-station subscriber that serves
// no parameters and writes nothing on DDS, takes ProcessParticipant and a ProcessWorker without
// `serve`: its input is every sample in arrival order (capacity kFoxgloveBridgeQueue, oldest
// dropped and counted, so poses, maps and diagnostics are not superseded), the fused frames
// themselves wait in a Handoff of capacity 1 (newest wins, counted) under the bridge's mutex, and
// the `diagnostics` hook publishes its status on its WebSocket channel once a second. No
// ProcessServices: its status is no DDS Diagnostics. Its per-client queues are the WebSocket
// server's own (src/foxglove).
#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "DiagnosticsPubSubTypes.h"
#include "ParameterPubSubTypes.h"
#include "glassfuse/components/parameter_service.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"

namespace glassfuse {

// The caller's participant when given (not owned), otherwise one of its own from `transport`.
// Throws dds::DdsError (and security errors) when an own one cannot be made.
class ProcessParticipant {
 public:
  ProcessParticipant(dds::Participant* shared, const dds::TransportOptions& transport);
  dds::Participant& operator*() const { return *participant_; }
  dds::Participant* operator->() const { return participant_; }

 private:
  std::unique_ptr<dds::Participant> owned_;
  dds::Participant* participant_ = nullptr;
};

template <class T>
class Handoff {
 public:
  explicit Handoff(size_t capacity = 1) : slots_(std::max<size_t>(capacity, 1)) {}

  // Swaps `item` in; `item` then holds a spent buffer (or the oldest waiting item, dropped when the
  // hand-off was full). Returns true when an item was dropped: the caller counts it.
  bool push(T& item) {
    if (count_ == slots_.size()) {
      std::swap(item, slots_[head_]);  // the oldest gives way; the newest takes the last place
      head_ = (head_ + 1) % slots_.size();
      return true;
    }
    std::swap(item, slots_[(head_ + count_) % slots_.size()]);
    ++count_;
    return false;
  }

  // Swaps the oldest waiting item into `out` (whose buffers go back into the ring); false if none.
  bool pop(T& out) {
    if (count_ == 0) return false;
    std::swap(out, slots_[head_]);
    head_ = (head_ + 1) % slots_.size();
    --count_;
    return true;
  }

  bool empty() const { return count_ == 0; }
  size_t size() const { return count_; }
  size_t capacity() const { return slots_.size(); }

 private:
  std::vector<T> slots_;
  size_t head_ = 0, count_ = 0;
};

using DiagnosticsWriter = dds::Writer<msg::Diagnostics, msg::DiagnosticsPubSubType>;
using ParameterRequestReader = dds::Reader<msg::ParameterRequest, msg::ParameterRequestPubSubType>;

// The service topics' names, with the process's namespace applied already.
struct ServiceTopics {
  std::string diagnostics;
  std::string parameter_request, parameter_reply, parameter_events;  // unused without a parameter table
};

class ProcessServices {
 public:
  // The writers (profile "service_writer") and, with `table`, the ParameterService; requests are
  // read only once listen() is called, so the worker that serves them can be started in between.
  ProcessServices(dds::Participant& participant, std::string fqn, const ServiceTopics& topics,
                  std::optional<ParameterTableAccess> table = std::nullopt);
  ~ProcessServices();  // the request reader first: no callback after it
  ProcessServices(const ProcessServices&) = delete;
  ProcessServices& operator=(const ProcessServices&) = delete;

  // Creates the request reader (profile "service_reader"); `on_request` runs on a listener thread.
  void listen(std::function<void(msg::ParameterRequest&&)> on_request);
  // Stops reading requests (before the worker that serves them stops); idempotent.
  void stop_listening();
  // On the worker thread: answers a request (nothing without a parameter table).
  void serve(const msg::ParameterRequest& request);

  // Stamps (wall clock), numbers and names `d`, then writes it.
  bool write_diagnostics(msg::Diagnostics& d);

  // What Fast DDS reports for the request reader (0 before listen()).
  unsigned long long requests_lost() const;
  unsigned long long requests_rejected() const;
  const std::string& fqn() const { return fqn_; }

 private:
  dds::Participant& participant_;
  const std::string fqn_;
  const std::string request_topic_;
  DiagnosticsWriter diagnostics_writer_;
  std::unique_ptr<ParameterReplyWriter> reply_writer_;
  std::unique_ptr<ParameterEventWriter> event_writer_;
  std::unique_ptr<ParameterService> parameter_service_;  // worker thread only
  std::unique_ptr<ParameterRequestReader> request_reader_;
  uint64_t diagnostics_seq_ = 0;
};

// What a worker does; every hook runs on the worker thread. Unset hooks are skipped.
template <class Input>
struct WorkerHooks {
  std::function<void(msg::ParameterRequest&)> serve;  // each request, before the input
  std::function<void(Input&)> process;                // the input taken from the hand-off
  std::function<void()> after;                        // every round: what is due (a map publication)
  // A time the worker must wake at for `after` (besides inputs and diagnostics); none = no such time.
  std::function<std::optional<std::chrono::steady_clock::time_point>()> wake_at;
  std::function<std::chrono::steady_clock::duration()> diagnostics_period;  // read after each publication
  std::function<void()> diagnostics;
  const char* thread_name = nullptr;  // for top -H, perf, bench_system (at most 15 characters)
};

template <class Input>
class ProcessWorker {
 public:
  using Clock = std::chrono::steady_clock;

  // Starts the thread; `capacity` 1 is newest-wins.
  explicit ProcessWorker(WorkerHooks<Input> hooks, size_t capacity = 1)
      : hooks_(std::move(hooks)), inputs_(capacity) {
    thread_ = std::thread([this] {
      if (hooks_.thread_name != nullptr) pthread_setname_np(pthread_self(), hooks_.thread_name);
      run();
    });
  }
  ~ProcessWorker() { stop(); }
  ProcessWorker(const ProcessWorker&) = delete;
  ProcessWorker& operator=(const ProcessWorker&) = delete;

  // Listener side. Swaps `input` in (it gets a spent buffer back); true if a waiting input was
  // dropped for it (the caller counts it, e.g. as "superseded").
  bool offer(Input& input) {
    bool dropped = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      dropped = inputs_.push(input);
    }
    wake_.notify_one();
    return dropped;
  }

  void request(msg::ParameterRequest&& request) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      requests_.push_back(std::move(request));
    }
    wake_.notify_one();
  }

  // Ends the loop after the round in progress and joins; idempotent. Stop the readers first.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  Clock::duration period() const { return hooks_.diagnostics_period ? hooks_.diagnostics_period() : Clock::duration::max() / 2; }

  void run() {
    auto next_diagnostics = Clock::now() + period();
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      auto until = next_diagnostics;
      if (hooks_.wake_at) {
        if (const auto at = hooks_.wake_at()) until = std::min(until, *at);
      }
      wake_.wait_until(lock, until, [this] { return stopping_ || !inputs_.empty() || !requests_.empty(); });
      if (stopping_) break;
      std::deque<msg::ParameterRequest> todo;
      todo.swap(requests_);
      const bool have_input = inputs_.pop(working_);
      lock.unlock();
      // Requests between two inputs: a batch never lands in the middle of one.
      if (hooks_.serve) {
        for (auto& r : todo) hooks_.serve(r);
      }
      if (have_input && hooks_.process) hooks_.process(working_);
      if (hooks_.after) hooks_.after();
      if (Clock::now() >= next_diagnostics) {
        if (hooks_.diagnostics) hooks_.diagnostics();
        next_diagnostics = Clock::now() + period();
      }
      lock.lock();
    }
  }

  const WorkerHooks<Input> hooks_;
  std::mutex mutex_;  // guards the three below
  std::condition_variable wake_;
  bool stopping_ = false;
  Handoff<Input> inputs_;
  std::deque<msg::ParameterRequest> requests_;
  Input working_;  // worker thread only
  std::thread thread_;  // last: it starts once everything above exists
};

}  // namespace glassfuse
