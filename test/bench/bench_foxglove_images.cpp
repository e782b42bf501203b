// What the Foxglove bridge sends per depth image (docs/foxglove.md, "Why raw images"): a
// sensor_msgs/Image (16UC1 mm, as the node's output, or 32FC1 m) against a sensor_msgs/CompressedImage
// png, on the simulator's frames. Reports the encode time and the bytes per frame.
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>

#include "bench_frames.hpp"
#include "glassfuse/ros/conversion.hpp"

namespace {

using glassfuse::bench::bench_frames;

const cv::Mat& bench_depth() { return bench_frames()[0].frames[0].depth; }

void BM_Image16UC1(benchmark::State& state) {
  size_t bytes = 0;
  const cv::Mat& depth = bench_depth();  // rendered once, outside the timing
  for (auto _ : state) {
    const auto m = glassfuse::ros::image_message(depth, 1, "tof");
    bytes = glassfuse::ros::encode_cdr(m).size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

void BM_Image32FC1(benchmark::State& state) {
  size_t bytes = 0;
  cv::Mat metres;
  const cv::Mat& depth = bench_depth();
  for (auto _ : state) {
    depth.convertTo(metres, CV_32F, 1e-3);
    const auto m = glassfuse::ros::image_message(metres, 1, "tof");
    bytes = glassfuse::ros::encode_cdr(m).size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

// Foxglove's CompressedImage panel decodes png in the browser; a 16-bit png is what keeps the mm.
void BM_CompressedPng16(benchmark::State& state) {
  size_t bytes = 0;
  std::vector<uint8_t> png;
  const cv::Mat& depth = bench_depth();
  for (auto _ : state) {
    cv::imencode(".png", depth, png, {cv::IMWRITE_PNG_COMPRESSION, static_cast<int>(state.range(0))});
    bytes = png.size() + 40;  // + header, format string and lengths of the CDR message
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

BENCHMARK(BM_Image16UC1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Image32FC1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CompressedPng16)->Arg(1)->Arg(3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
