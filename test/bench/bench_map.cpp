// Google Benchmark: the map stage per frame (docs/map.md). Target: <= 0.5 ms with 20 panes in the
// map, nothing when map.enabled is false. The camera turns 7 deg per frame inside a ring of 20
// confirmed panes (3-4 in view); the frame has no return at all, so every pane pixel in view is
// filled: the stage's worst case. Arguments: panes in the map, 0/1 map.enabled, 0/1 in place (the
// node's path, MapStage::apply_in_place; 0: apply, which copies the result when a pane is in view),
// 0/1 map.fill_openings (its walls in view are sampled and classified; with no return at all
// nothing lies in them, so no opening is searched further).
// BM_MapStageWall: the same ring, the camera still before the first pane's wall, which returns
// around two openings (the pane's own and a window beside it): what the openings search and fill
// (docs/map.md, stage 5) cost on a frame that has them. Argument: 0/1 map.fill_openings.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/synthetic.hpp"
#include "glassfuse/map/map_stage.hpp"

namespace glassfuse::bench {
namespace {

CameraIntrinsics vga() { return test::vga_intrinsics(); }

// Panes on a ring of radius 2.5 m around the origin, each 1.0 m wide and 1.2 m tall, facing in.
void fill_ring(MapStage& stage, int panes) {
  PipelineResult empty;
  empty.fused = cv::Mat::zeros(480, 640, CV_16UC1);
  empty.mask = cv::Mat::zeros(480, 640, CV_8UC1);
  // Observations go in through the stage's own path: a detection per pane, seen head-on 3 times.
  const CameraIntrinsics k = vga();
  for (int p = 0; p < panes; ++p) {
    const double yaw = 2 * M_PI * p / panes;
    CameraPose pose;
    pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()));
    PipelineResult seen = empty;
    seen.mask = cv::Mat::zeros(480, 640, CV_8UC1);
    const int half_w = static_cast<int>(k.fx * 0.5 / 2.5), half_h = static_cast<int>(k.fy * 0.6 / 2.5);
    const cv::Rect box(320 - half_w, 240 - half_h, 2 * half_w, 2 * half_h);
    seen.mask(box).setTo(255);
    GlassDetection d;
    d.pixel = {319.5f, 239.5f};
    d.depth_m = 2.5f;
    d.plane = pane_from_speckle(d.pixel, d.depth_m, k);
    d.region = box;
    d.filled_pixels = static_cast<uint32_t>(box.area());
    seen.detections.push_back(d);
    const cv::Mat metric = cv::Mat::zeros(480, 640, CV_32FC1);
    for (int n = 0; n < 3; ++n) stage.apply(seen, metric, k, n, pose);
  }
}

void BM_MapStage(benchmark::State& state) {
  const int panes = static_cast<int>(state.range(0));
  const bool in_place = state.range(2) != 0;
  MapParams params;
  params.enabled = state.range(1) != 0;
  params.fill_openings = state.range(3) != 0;
  params.drop_count = 1 << 20;  // nothing contradicts here; keep the ring intact
  params.max_panes = 64;
  params.tentative_max_age_s = 1e6;
  MapParams fill = params;
  fill.enabled = true;
  MapStage stage(fill);
  fill_ring(stage, panes);
  stage.set_parameters(params);
  if (params.enabled && static_cast<int>(stage.map().confirmed_count()) != panes) {
    state.SkipWithError("the ring did not confirm");
    return;
  }
  PipelineResult frame;
  frame.fused = cv::Mat::zeros(480, 640, CV_16UC1);
  frame.mask = cv::Mat::zeros(480, 640, CV_8UC1);
  const cv::Mat metric = cv::Mat::zeros(480, 640, CV_32FC1);
  const CameraIntrinsics k = vga();
  double yaw = 0;
  int64_t stamp = 0;
  uint64_t filled = 0, drawn = 0;
  for (auto _ : state) {
    CameraPose pose;
    pose.stamp_ns = stamp += 100'000'000;
    pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw += 7 * M_PI / 180, Eigen::Vector3d::UnitY()));
    if (in_place) {
      // What the pipeline does to its own result every frame before the map draws into it.
      state.PauseTiming();
      frame.mask.setTo(0);
      frame.fused.setTo(0);  // no return at all, as in the copying case
      frame.detections.clear();
      state.ResumeTiming();
      stage.apply_in_place(frame, metric, k, pose.stamp_ns, pose);
      benchmark::DoNotOptimize(frame.mask.data);
    } else {
      const PipelineResult& out = stage.apply(frame, metric, k, pose.stamp_ns, pose);
      benchmark::DoNotOptimize(out.mask.data);
    }
    filled += stage.last_frame().filled_pixels;
    drawn += static_cast<uint64_t>(stage.last_frame().panes_drawn);
  }
  state.counters["filled_px"] = benchmark::Counter(static_cast<double>(filled), benchmark::Counter::kAvgIterations);
  state.counters["panes_drawn"] = benchmark::Counter(static_cast<double>(drawn), benchmark::Counter::kAvgIterations);
}

void BM_MapStageWall(benchmark::State& state) {
  MapParams params;
  params.drop_count = 1 << 20;
  params.max_panes = 64;
  params.tentative_max_age_s = 1e6;
  MapStage stage(params);
  fill_ring(stage, 20);
  params.fill_openings = state.range(0) != 0;
  stage.set_parameters(params);
  const CameraIntrinsics k = vga();
  // The wall at 2.5 m (in mm), the pane's opening and a window 1.3 m to its right: no returns.
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(2500));
  const int half_w = static_cast<int>(k.fx * 0.5 / 2.5), half_h = static_cast<int>(k.fy * 0.6 / 2.5);
  depth(cv::Rect(320 - half_w, 240 - half_h, 2 * half_w, 2 * half_h)).setTo(0);
  depth(cv::Rect(320 + static_cast<int>(k.fx * 0.8 / 2.5), 240 - half_h, static_cast<int>(k.fx * 0.4 / 2.5), 2 * half_h))
      .setTo(0);
  cv::Mat metric;
  depth.convertTo(metric, CV_32FC1, 0.001);
  PipelineResult frame;
  frame.mask = cv::Mat::zeros(480, 640, CV_8UC1);
  frame.fused = depth.clone();
  int64_t stamp = 0;
  uint64_t filled = 0, openings = 0;
  for (auto _ : state) {
    CameraPose pose;
    pose.stamp_ns = stamp += 100'000'000;
    state.PauseTiming();
    frame.mask.setTo(0);
    depth.copyTo(frame.fused);
    frame.detections.clear();
    state.ResumeTiming();
    stage.apply_in_place(frame, metric, k, pose.stamp_ns, pose);
    benchmark::DoNotOptimize(frame.mask.data);
    filled += stage.last_frame().filled_pixels;
    openings += static_cast<uint64_t>(stage.last_frame().openings);
  }
  state.counters["filled_px"] = benchmark::Counter(static_cast<double>(filled), benchmark::Counter::kAvgIterations);
  state.counters["openings"] = benchmark::Counter(static_cast<double>(openings), benchmark::Counter::kAvgIterations);
}

BENCHMARK(BM_MapStageWall)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_MapStage)
    ->Args({20, 0, 0, 1})
    ->Args({0, 1, 0, 1})
    ->Args({20, 1, 0, 1})
    ->Args({20, 1, 1, 0})
    ->Args({20, 1, 1, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace glassfuse::bench

BENCHMARK_MAIN();
