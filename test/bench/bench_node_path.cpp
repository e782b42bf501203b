// Google Benchmark: what the node does to a frame after the pipeline, per frame kind: the
// FusedDepth conversion, the compressed (radio link) copy, and the DDS writes of both to a reader
// in another participant (shared memory, intraprocess delivery off). Time, compressed size and
// heap allocations per frame in steady state, counted as bench_pipeline counts them.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include <atomic>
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

// One DDS write of a fused frame (raw or compressed) to a reader of another participant over
// shared memory. Allocations are the writer's side and the middleware's threads while it runs.
template <class Message, class PubSubType>
void write_benchmark(benchmark::State& state, const std::vector<Message>& messages, const char* reader_profile,
                     const char* writer_profile, int domain) {
  dds::TransportOptions t;
  t.domain_id = domain;
  t.mode = dds::TransportMode::kShmOnly;
  dds::Participant sender(t), receiver(t);
  std::atomic<size_t> received{0};
  dds::Reader<Message, PubSubType> reader(receiver, "bench/write", reader_profile,
                                          [&](Message&&) { received.fetch_add(1); });
  dds::Writer<Message, PubSubType> writer(sender, "bench/write", writer_profile);
  if (!writer.wait_for_readers(1, 5s)) {
    state.SkipWithError("reader did not match");
    return;
  }
  std::this_thread::sleep_for(200ms);
  for (int w = 0; w < 20; ++w) writer.write(messages[static_cast<size_t>(w) % messages.size()]);  // warm
  std::this_thread::sleep_for(100ms);
  size_t i = 0;
  uint64_t allocs = 0;
  for (auto _ : state) {
    const uint64_t before = allocations();
    writer.write(messages[i]);
    allocs += allocations() - before;
    i = (i + 1) % messages.size();
    state.PauseTiming();
    std::this_thread::sleep_for(2ms);  // the reader takes it; the next write is not a burst
    state.ResumeTiming();
  }
  state.counters["allocs_per_frame"] = static_cast<double>(allocs) / static_cast<double>(state.iterations());
}

void BM_WriteRaw(benchmark::State& state) {
  state.SetLabel(bench_frames()[0].kind);
  write_benchmark<msg::FusedDepth, msg::FusedDepthPubSubType>(state, processed(0).fused, "fused_reader_reliable",
                                                               "fused_writer", 190);
}

void BM_WriteCompressed(benchmark::State& state) {
  state.SetLabel(bench_frames()[0].kind);
  std::vector<msg::CompressedFusedDepth> messages;
  msg_conversion::FusedCompressor compressor;
  for (const auto& f : processed(0).fused) {
    msg::CompressedFusedDepth c;
    compressor.compress(f, messages.size(), c);
    messages.push_back(std::move(c));
  }
  write_benchmark<msg::CompressedFusedDepth, msg::CompressedFusedDepthPubSubType>(
      state, messages, "fused_compressed_reader", "fused_compressed_writer", 191);
}

#define GLASSFUSE_KINDS ->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_Compress)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Decompress) GLASSFUSE_KINDS;
BENCHMARK(BM_FillFusedDepth) GLASSFUSE_KINDS;
BENCHMARK(BM_WriteRaw)->Unit(benchmark::kMicrosecond)->Iterations(200);
BENCHMARK(BM_WriteCompressed)->Unit(benchmark::kMicrosecond)->Iterations(200);

}  // namespace
}  // namespace glassfuse::bench

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  glassfuse::test::switch_off_intraprocess_delivery();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
