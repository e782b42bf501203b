// Google Benchmark: the pipeline per stage and whole, on three kinds of frame, beside a filter2D
// reference of the speckle scoring. Run through scripts/bench (Release); CI only builds it.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "allocation_counter.hpp"
#include "bench_frames.hpp"
#include "glassfuse/empty_regions.hpp"
#include "glassfuse/empty_space.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/roi.hpp"
#include "glassfuse/speckle_detector.hpp"

namespace glassfuse::bench {
namespace {

const BenchFrame& frame_kind(int index) { return bench_frames()[static_cast<size_t>(index)]; }

// The 0/1 validity map of a frame, as the pipeline hands it to the detector (no sonar filter).
cv::Mat validity(const DepthFrameView& frame) {
  cv::Mat valid = frame.depth > 0;
  return valid / 255;
}

void run_pipeline(benchmark::State& state, const BenchFrame& kind, const PipelineParameters& params) {
  Pipeline pipeline(params);
  int64_t stamp = 0;
  size_t i = 0;
  // Warm up: buffers sized, tracks confirmed.
  for (size_t w = 0; w < kind.frames.size(); ++w) {
    DepthFrameView f = kind.frames[w];
    f.stamp_ns = stamp += 100'000'000;
    SonarReading s = kind.sonar[w];
    s.stamp_ns = f.stamp_ns;
    pipeline.process(f, s);
  }
  StageTimings sum;
  uint64_t allocations_in_loop = 0;
  size_t detections = 0;
  for (auto _ : state) {
    DepthFrameView f = kind.frames[i];
    f.stamp_ns = stamp += 100'000'000;
    SonarReading s = kind.sonar[i];
    s.stamp_ns = f.stamp_ns;
    const uint64_t before = allocations();
    const PipelineResult& r = pipeline.process(f, s);
    allocations_in_loop += allocations() - before;
    benchmark::DoNotOptimize(r.mask.data);
    detections += r.detections.size();
    sum.convert_us += r.timings.convert_us;
    sum.sonar_us += r.timings.sonar_us;
    sum.speckle_us += r.timings.speckle_us;
    sum.verify_us += r.timings.verify_us;
    sum.regions_us += r.timings.regions_us;
    sum.fill_us += r.timings.fill_us;
    i = (i + 1) % kind.frames.size();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["convert_us"] = sum.convert_us / n;
  state.counters["sonar_us"] = sum.sonar_us / n;
  state.counters["speckle_us"] = sum.speckle_us / n;
  state.counters["verify_us"] = sum.verify_us / n;
  state.counters["regions_us"] = sum.regions_us / n;
  state.counters["fill_us"] = sum.fill_us / n;
  state.counters["allocs_per_frame"] = static_cast<double>(allocations_in_loop) / n;
  state.counters["detections_per_frame"] = static_cast<double>(detections) / n;
}

// range(0): frame kind, with its preset.
void BM_Pipeline(benchmark::State& state) {
  const BenchFrame& kind = frame_kind(static_cast<int>(state.range(0)));
  state.SetLabel(kind.kind);
  run_pipeline(state, kind, make_preset(kind.preset));
}

// Frame kind range(0) with its preset, speckle.scale_mode range(1) (0 fixed, 1 sonar, 2 multi) and,
// when `budget_arg`, speckle.max_candidates from range(2).
void run_scale_mode(benchmark::State& state, bool budget_arg) {
  const BenchFrame& kind = frame_kind(static_cast<int>(state.range(0)));
  PipelineParameters params = make_preset(kind.preset);
  params.speckle.scale_mode = static_cast<ScaleMode>(state.range(1));
  std::string label = kind.kind + std::string(" ") + scale_mode_name(params.speckle.scale_mode);
  if (budget_arg) {
    params.speckle.max_candidates = static_cast<int>(state.range(2));
    label += " budget " + std::to_string(params.speckle.max_candidates);
  }
  state.SetLabel(label);
  run_pipeline(state, kind, params);
}

void BM_PipelineScaleMode(benchmark::State& state) { run_scale_mode(state, false); }

// range(2): the blobs measured per frame (16 before 2026-12-22, 64 since), side by side.
void BM_PipelineBudget(benchmark::State& state) { run_scale_mode(state, true); }

// The fill's enclosed returns (docs/pipeline.md, section 8) off (range(1) 0, the paper's fill) and
// on (1, the default), side by side on each frame kind with its preset.
void BM_PipelineEnclosedReturns(benchmark::State& state) {
  const BenchFrame& kind = frame_kind(static_cast<int>(state.range(0)));
  PipelineParameters params = make_preset(kind.preset);
  params.reprojection.enclosed_returns = state.range(1) != 0;
  state.SetLabel(kind.kind + std::string(params.reprojection.enclosed_returns ? " enclosed returns" : " paper fill"));
  run_pipeline(state, kind, params);
}

// Disk and ring responses in the ROI, the project's way (exact, per-row prefix sums).
void BM_Scoring(benchmark::State& state) {
  const BenchFrame& kind = frame_kind(static_cast<int>(state.range(0)));
  state.SetLabel(kind.kind);
  const cv::Mat valid = validity(kind.frames[0]);
  const cv::Rect roi = centred_roi(valid.size(), RoiParams{});
  SpeckleDetector detector{SpeckleParams{}};
  for (auto _ : state) {
    detector.compute_responses(valid, roi);
    benchmark::DoNotOptimize(detector.disk_response().data);
  }
}

// The straightforward reference: cv::filter2D of the 0/1 image with the paper's normalised kernels
// (zero outside the image), over the ROI plus its border. test_core checks both agree.
void BM_ScoringFilter2D(benchmark::State& state) {
  const BenchFrame& kind = frame_kind(static_cast<int>(state.range(0)));
  state.SetLabel(kind.kind);
  const cv::Mat valid = validity(kind.frames[0]);
  const cv::Rect roi = centred_roi(valid.size(), RoiParams{});
  const SpeckleParams p;
  const cv::Mat disk = bright_disk_kernel(p.r_bright), ring = dark_ring_kernel(p.r_in, p.r_out);
  cv::Mat as_float, disk_response, ring_response;
  for (auto _ : state) {
    valid(roi).convertTo(as_float, CV_32F);
    // The ROI's own border is the image inside it: take the padded window, filter, crop.
    const int pad = p.r_out;
    const cv::Rect padded = cv::Rect(roi.x - pad, roi.y - pad, roi.width + 2 * pad, roi.height + 2 * pad) &
                            cv::Rect(0, 0, valid.cols, valid.rows);
    valid(padded).convertTo(as_float, CV_32F);
    cv::filter2D(as_float, disk_response, CV_32F, disk, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
    cv::filter2D(as_float, ring_response, CV_32F, ring, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
    benchmark::DoNotOptimize(disk_response.data);
    benchmark::DoNotOptimize(ring_response.data);
  }
}

void BM_EmptySpacePrepare(benchmark::State& state) {
  const BenchFrame& kind = frame_kind(static_cast<int>(state.range(0)));
  state.SetLabel(kind.kind);
  const cv::Mat valid = validity(kind.frames[0]);
  EmptySpaceCheck check{EmptySpaceParams{}};
  for (auto _ : state) check.prepare(valid);
}

void BM_EmptyRegions(benchmark::State& state) {
  const BenchFrame& kind = frame_kind(static_cast<int>(state.range(0)));
  state.SetLabel(kind.kind);
  const cv::Mat valid = validity(kind.frames[0]);
  EmptyRegionSegmenter segmenter{EmptyRegionParams{}};
  for (auto _ : state) segmenter.segment(valid);
  state.counters["regions"] = segmenter.region_count();
}

#define GLASSFUSE_KINDS ->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_Pipeline) GLASSFUSE_KINDS;
// The scale modes side by side on the same frames (docs/performance.md).
BENCHMARK(BM_PipelineScaleMode)->ArgsProduct({{0, 1, 2}, {0, 1, 2}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PipelineEnclosedReturns)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PipelineBudget)->ArgsProduct({{0, 1, 2}, {1, 2}, {16, 64}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Scoring) GLASSFUSE_KINDS;
BENCHMARK(BM_ScoringFilter2D) GLASSFUSE_KINDS;
BENCHMARK(BM_EmptySpacePrepare) GLASSFUSE_KINDS;
BENCHMARK(BM_EmptyRegions) GLASSFUSE_KINDS;

}  // namespace
}  // namespace glassfuse::bench

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core, as the targets are stated; the node does the same
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
