// Google Benchmark: one VGA frame into an occupancy octree (docs/mapping.md). Target: <= 20 ms per
// 640x480 frame at 5 cm on one core, so the mapper keeps up with 10 Hz. The frames are the
// simulator's (a pane with clutter behind it, a room without glass), their depth converted to
// metres once; the camera pose moves 2 cm per frame so the tree keeps growing a little, as in
// flight. Arguments: stride (pixels between rays in x and y), then no_return_stride (0: pixels
// without a return free nothing).
#include <benchmark/benchmark.h>

#include "bench_frames.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"

namespace glassfuse::bench {
namespace {

void BM_OccupancyIntegrate(benchmark::State& state) {
  occupancy::OccupancyParams params;
  params.stride = static_cast<int>(state.range(0));
  params.free_no_return = state.range(1) != 0;
  params.no_return_stride = static_cast<int>(std::max(state.range(0), state.range(1)));
  std::vector<cv::Mat> metres;
  std::vector<CameraIntrinsics> intrinsics;
  for (const auto& kind : bench_frames()) {
    for (const auto& f : kind.frames) {
      cv::Mat m;
      f.depth.convertTo(m, CV_32FC1, f.depth.type() == CV_32FC1 ? 1.0 : 0.001);
      metres.push_back(m);
      intrinsics.push_back(f.intrinsics);
    }
  }
  occupancy::OccupancyMap map(params);
  size_t i = 0, rays = 0;
  CameraPose pose;
  for (auto _ : state) {
    pose.position.z() = 0.02 * static_cast<double>(i % 50);
    rays += map.integrate(metres[i % metres.size()], cv::Mat(), intrinsics[i % metres.size()], pose).rays;
    ++i;
  }
  state.counters["rays_per_frame"] = static_cast<double>(rays) / static_cast<double>(std::max<size_t>(1, i));
}
BENCHMARK(BM_OccupancyIntegrate)
    ->Args({4, 0})
    ->Args({4, 16})
    ->Args({4, 32})
    ->Args({6, 0})
    ->Args({6, 24})
    ->Args({6, 30})
    ->Args({8, 0})
    ->Args({8, 32})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

}  // namespace
}  // namespace glassfuse::bench

BENCHMARK_MAIN();
