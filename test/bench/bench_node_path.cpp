// Google Benchmark: what the node does to a frame after the pipeline, per frame kind: the
// FusedDepth conversion, the compressed (radio link) copy, and the DDS writes of both to a reader
// in another participant (shared memory, intraprocess delivery off), in this process or (the
// *Remote variants, the writer's side alone) in a child process. Time, compressed size and heap
// allocations per frame in steady state, counted as bench_pipeline counts them.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <optional>
#include <thread>

#include "CompressedFusedDepthPubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "allocation_counter.hpp"
#include "bench_frames.hpp"
#include "glassfuse/components/compressed_conversion.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/pipeline.hpp"
#include "support/intraprocess.hpp"
#include "support/spawn.hpp"

namespace glassfuse::bench {
namespace {

using namespace std::chrono_literals;

// The pipeline's result for each frame of a kind, and the input message it came from.
struct Processed {
  std::vector<msg::DepthFrame> inputs;
  std::vector<msg::FusedDepth> fused;
};

const Processed& processed(int kind_index) {
  static std::vector<Processed> all = [] {
    std::vector<Processed> out;
    for (const BenchFrame& kind : bench_frames()) {
      Processed p;
      Pipeline pipeline(make_preset(kind.preset));
      for (size_t i = 0; i < kind.frames.size(); ++i) {
        msg::DepthFrame in;
        msg_conversion::fill_depth_frame(kind.frames[i].depth, kind.frames[i].intrinsics, kind.frames[i].stamp_ns,
                                         i, "tof", in);
        const PipelineResult& r = pipeline.process(kind.frames[i], kind.sonar[i]);
        msg::FusedDepth f;
        msg_conversion::fill_fused_depth(in, r, 0, f);
        p.inputs.push_back(std::move(in));
        p.fused.push_back(std::move(f));
      }
      out.push_back(std::move(p));
    }
    return out;
  }();
  return all[static_cast<size_t>(kind_index)];
}

// Second argument: the depth format, 0 the one the node sends, 1 the older one (side by side).
void BM_Compress(benchmark::State& state) {
  const Processed& p = processed(static_cast<int>(state.range(0)));
  const auto format = state.range(1) == 0 ? codec::DepthFormat::kZigzagDeltaPlanes : codec::DepthFormat::kDeltaPlanes;
  state.SetLabel(bench_frames()[static_cast<size_t>(state.range(0))].kind + std::string(" ") +
                 codec::depth_format_name(format));
  msg_conversion::FusedCompressor compressor(format);
  msg::CompressedFusedDepth out;
  for (const auto& f : p.fused) compressor.compress(f, 0, out);  // warm: buffers at their size
  size_t i = 0, bytes = 0, largest = 0;
  uint64_t allocs = 0;
  for (auto _ : state) {
    const uint64_t before = allocations();
    compressor.compress(p.fused[i], i, out);
    allocs += allocations() - before;
    const size_t size = out.depth().size() + out.glass_mask().size();
    bytes += size;
    largest = std::max(largest, size);
    i = (i + 1) % p.fused.size();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["KB_per_frame"] = static_cast<double>(bytes) / 1024.0 / n;
  state.counters["largest_KB"] = static_cast<double>(largest) / 1024.0;
  state.counters["ratio"] = static_cast<double>(p.fused[0].depth().size() + p.fused[0].glass_mask().size()) /
                            (static_cast<double>(bytes) / n);
  state.counters["allocs_per_frame"] = static_cast<double>(allocs) / n;
}

void BM_Decompress(benchmark::State& state) {
  const Processed& p = processed(static_cast<int>(state.range(0)));
  state.SetLabel(bench_frames()[static_cast<size_t>(state.range(0))].kind);
  msg_conversion::FusedCompressor compressor;
  msg_conversion::FusedDecompressor decompressor;
  msg::CompressedFusedDepth compressed;
  compressor.compress(p.fused[0], 0, compressed);
  msg::FusedDepth out;
  std::string reason;
  for (auto _ : state) benchmark::DoNotOptimize(decompressor.decompress(compressed, out, reason));
}

// PipelineResult -> FusedDepth message, as the worker does it (fill_fused_depth into a reused one).
void BM_FillFusedDepth(benchmark::State& state) {
  const BenchFrame& kind = bench_frames()[static_cast<size_t>(state.range(0))];
  const Processed& p = processed(static_cast<int>(state.range(0)));
  state.SetLabel(kind.kind);
  Pipeline pipeline(make_preset(kind.preset));
  std::vector<PipelineResult> results;
  for (size_t i = 0; i < kind.frames.size(); ++i) {
    PipelineResult r = pipeline.process(kind.frames[i], kind.sonar[i]);
    r.fused = r.fused.clone();  // the pipeline reuses its images: keep each frame's own
    r.mask = r.mask.clone();
    results.push_back(std::move(r));
  }
  msg::FusedDepth out;
  for (size_t i = 0; i < results.size(); ++i) msg_conversion::fill_fused_depth(p.inputs[i], results[i], 0, out);
  size_t i = 0;
  uint64_t allocs = 0;
  for (auto _ : state) {
    const uint64_t before = allocations();
    msg_conversion::fill_fused_depth(p.inputs[i], results[i], 0, out);
    allocs += allocations() - before;
    i = (i + 1) % results.size();
  }
  state.counters["allocs_per_frame"] = static_cast<double>(allocs) / static_cast<double>(state.iterations());
}

const char* g_self = nullptr;  // this binary, to start a receiver process

dds::TransportOptions write_transport(int domain, dds::TransportMode mode) {
  dds::TransportOptions t;
  t.domain_id = domain;
  t.mode = mode;
  return t;
}

// `bench_node_path --receiver raw|compressed DOMAIN MODE`: the reading side of the *Remote
// benchmarks, in a process of its own so that the writer's process counts only its own
// allocations. Exits when its parent is gone or after two minutes.
template <class Message, class PubSubType>
int run_receiver(int domain, dds::TransportMode mode, const char* reader_profile) {
  dds::Participant receiver(write_transport(domain, mode));
  dds::Reader<Message, PubSubType> reader(receiver, "bench/write", reader_profile, [](Message&&) {});
  const pid_t parent = getppid();
  for (int i = 0; i < 1200 && getppid() == parent; ++i) std::this_thread::sleep_for(100ms);
  return 0;
}

// One DDS write of a fused frame (raw or compressed) to a reader of another participant.
// `remote_mode`: kProfile for a reader in this process over shared memory (then the allocations
// include the reader's deserialisation), else a reader in a child process on that transport.
// Allocations: the whole process's while write() runs, and the writing thread's alone.
template <class Message, class PubSubType>
void write_benchmark(benchmark::State& state, const std::vector<Message>& messages, const char* reader_profile,
                     const char* writer_profile, int domain, dds::TransportMode remote_mode = dds::TransportMode::kProfile,
                     const char* receiver_kind = "") {
  const bool remote = remote_mode != dds::TransportMode::kProfile;
  const dds::TransportMode mode = remote ? remote_mode : dds::TransportMode::kShmOnly;
  dds::Participant sender(write_transport(domain, mode));
  std::optional<dds::Participant> receiver;
  std::optional<dds::Reader<Message, PubSubType>> reader;
  pid_t child = -1;
  if (remote) {
    child = test::spawn_process({g_self, "--receiver", receiver_kind, std::to_string(domain),
                                 std::to_string(static_cast<int>(remote_mode))});
  } else {
    receiver.emplace(write_transport(domain, mode));
    reader.emplace(*receiver, "bench/write", reader_profile, [](Message&&) {});
  }
  dds::Writer<Message, PubSubType> writer(sender, "bench/write", writer_profile);
  struct Reap {  // the receiver process goes with this benchmark, however it ends
    pid_t pid;
    ~Reap() {
      if (pid > 0) {
        kill(pid, SIGTERM);
        waitpid(pid, nullptr, 0);
      }
    }
  } reap{child};
  if (!writer.wait_for_readers(1, 10s)) {
    state.SkipWithError("reader did not match");
    return;
  }
  std::this_thread::sleep_for(200ms);
  for (int w = 0; w < 20; ++w) writer.write(messages[static_cast<size_t>(w) % messages.size()]);  // warm
  std::this_thread::sleep_for(100ms);
  size_t i = 0;
  uint64_t allocs = 0, own = 0;
  for (auto _ : state) {
    const uint64_t before = allocations(), own_before = allocations_on_this_thread();
    writer.write(messages[i]);
    allocs += allocations() - before;
    own += allocations_on_this_thread() - own_before;
    i = (i + 1) % messages.size();
    state.PauseTiming();
    std::this_thread::sleep_for(2ms);  // the reader takes it; the next write is not a burst
    state.ResumeTiming();
  }
  state.counters["allocs_per_frame"] = static_cast<double>(allocs) / static_cast<double>(state.iterations());
  state.counters["allocs_writing_thread"] = static_cast<double>(own) / static_cast<double>(state.iterations());
}

void BM_WriteRaw(benchmark::State& state) {
  state.SetLabel(bench_frames()[0].kind);
  write_benchmark<msg::FusedDepth, msg::FusedDepthPubSubType>(state, processed(0).fused, "fused_reader_reliable",
                                                               "fused_writer", 190);
}

std::vector<msg::CompressedFusedDepth> compressed_messages() {
  std::vector<msg::CompressedFusedDepth> messages;
  msg_conversion::FusedCompressor compressor;
  for (const auto& f : processed(0).fused) {
    msg::CompressedFusedDepth c;
    compressor.compress(f, messages.size(), c);
    messages.push_back(std::move(c));
  }
  return messages;
}

void BM_WriteCompressed(benchmark::State& state) {
  state.SetLabel(bench_frames()[0].kind);
  write_benchmark<msg::CompressedFusedDepth, msg::CompressedFusedDepthPubSubType>(
      state, compressed_messages(), "fused_compressed_reader", "fused_compressed_writer", 191);
}

// The writer's side alone: the reader in a child process, raw over shared memory (as onboard),
// compressed over UDP on 127.0.0.1 (as the ground station).
constexpr const char* kRawReaderProfile = "fused_reader_reliable";
constexpr const char* kCompressedReaderProfile = "fused_compressed_reader";

void BM_WriteRawRemote(benchmark::State& state) {
  state.SetLabel(std::string(bench_frames()[0].kind) + " shm, reader in another process");
  write_benchmark<msg::FusedDepth, msg::FusedDepthPubSubType>(state, processed(0).fused, kRawReaderProfile,
                                                               "fused_writer", 219, dds::TransportMode::kShmOnly, "raw");
}

void BM_WriteCompressedRemote(benchmark::State& state) {
  state.SetLabel(std::string(bench_frames()[0].kind) + " udp, reader in another process");
  write_benchmark<msg::CompressedFusedDepth, msg::CompressedFusedDepthPubSubType>(
      state, compressed_messages(), kCompressedReaderProfile, "fused_compressed_writer", 220,
      dds::TransportMode::kUdpLoopbackOnly, "compressed");
}

// The child process's side of the *Remote benchmarks: --receiver raw|compressed DOMAIN MODE.
int receiver_main(char** argv) {
  const int domain = std::stoi(argv[3]);
  const auto mode = static_cast<dds::TransportMode>(std::stoi(argv[4]));
  if (std::string(argv[2]) == "raw") {
    return run_receiver<msg::FusedDepth, msg::FusedDepthPubSubType>(domain, mode, kRawReaderProfile);
  }
  return run_receiver<msg::CompressedFusedDepth, msg::CompressedFusedDepthPubSubType>(domain, mode,
                                                                                      kCompressedReaderProfile);
}

#define GLASSFUSE_KINDS ->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_Compress)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Decompress) GLASSFUSE_KINDS;
BENCHMARK(BM_FillFusedDepth) GLASSFUSE_KINDS;
BENCHMARK(BM_WriteRaw)->Unit(benchmark::kMicrosecond)->Iterations(200);
BENCHMARK(BM_WriteCompressed)->Unit(benchmark::kMicrosecond)->Iterations(200);
BENCHMARK(BM_WriteRawRemote)->Unit(benchmark::kMicrosecond)->Iterations(200);
BENCHMARK(BM_WriteCompressedRemote)->Unit(benchmark::kMicrosecond)->Iterations(200);

}  // namespace
}  // namespace glassfuse::bench

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  glassfuse::test::switch_off_intraprocess_delivery();
  glassfuse::bench::g_self = argv[0];
  if (argc == 5 && std::string(argv[1]) == "--receiver") return glassfuse::bench::receiver_main(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
