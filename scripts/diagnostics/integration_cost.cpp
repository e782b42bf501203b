// Map diagnostic (scripts/diagnostics/build): fused-map integration with and without the rays seen through the glass, side by side. usage: integration_cost DATASET RESULT
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"
#include "glassfuse/tools/evaluation.hpp"
using namespace glassfuse;
namespace fs = std::filesystem;
int main(int, char** argv) {
  const io::Dataset ds = io::Dataset::open(argv[1]);
  const auto results = tools::result_by_index(argv[2]);
  occupancy::OccupancyMap a, b;
  std::vector<double> ta, tb;
  size_t extra = 0;
  for (size_t i = 0; i < ds.frames().size(); ++i) {
    const auto& pose = ds.poses()[i];
    cv::Mat raw, fused;
    ds.load_depth(i).convertTo(raw, CV_32FC1, 0.001);
    const auto& r = results.at(ds.frames()[i].index);
    tools::read_png((fs::path(argv[2]) / r.fused).string(), CV_16UC1).convertTo(fused, CV_32FC1, 0.001);
    const cv::Mat mask = tools::read_png((fs::path(argv[2]) / r.mask).string(), CV_8UC1);
    ta.push_back(a.integrate(fused, mask, ds.info().intrinsics, pose).elapsed_us);
    const auto s = b.integrate(fused, mask, ds.info().intrinsics, pose, raw);
    tb.push_back(s.elapsed_us);
    extra += s.through_glass;
  }
  auto med = [](std::vector<double> v) { std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end()); return v[v.size() / 2]; };
  std::printf("median ms: fused only %.1f, with through-glass returns %.1f (ratio %.2f); through-glass rays per frame %.0f\n",
              med(ta) * 1e-3, med(tb) * 1e-3, med(tb) / med(ta), double(extra) / ds.frames().size());
}
