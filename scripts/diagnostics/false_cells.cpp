// Map diagnostic (scripts/diagnostics/build): where the fused map's false-occupied cells lie and which frames' pixels put them there.
// usage: false_cells DATASET RESULT
#include <octomap/OcTree.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/scene_file.hpp"
#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/occupancy/map_metric.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/occupancy_build.hpp"

using namespace glassfuse;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  const io::Dataset dataset = io::Dataset::open(argv[1]);
  const std::string result = argv[2];
  tools::OccupancyBuildOptions options;
  const auto maps = tools::build_occupancy_maps(dataset, result, options);
  const auto objects = io::read_scene((fs::path(dataset.dir()) / "scene.yaml").string());
  const double res = options.params.resolution_m;
  occupancy::SurfaceReference all(objects, res);
  std::vector<std::unique_ptr<occupancy::SurfaceReference>> each;
  for (const auto& o : objects) each.push_back(std::make_unique<occupancy::SurfaceReference>(std::vector<sim::SceneObject>{o}, res));
  struct Info {
    double x, y, z, distance;
    int nearest;
    bool glass;
    std::map<int, std::array<int, 4>> frames;  // frame -> pixels ending here: [raw return/speckle fill/map fill/other]
  };
  std::map<octomap::OcTreeKey, Info, bool (*)(const octomap::OcTreeKey&, const octomap::OcTreeKey&)> cells(
      [](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
        return std::tie(a.k[0], a.k[1], a.k[2]) < std::tie(b.k[0], b.k[1], b.k[2]);
      });
  const auto& tree = maps.fused.tree();
  for (const auto& c : maps.fused.occupied_cells()) {
    const double d = all.distance_to_surface({c.x, c.y, c.z});
    if (d <= res) continue;
    int nearest = -1;
    double best = 1e9;
    for (size_t i = 0; i < each.size(); ++i) {
      const double di = each[i]->distance_to_surface({c.x, c.y, c.z});
      if (di < best) best = di, nearest = static_cast<int>(i);
    }
    cells[tree.coordToKey(c.x, c.y, c.z)] = {c.x, c.y, c.z, d, nearest, c.glass, {}};
  }
  // Second pass: which pixels of which frames end in those cells.
  const auto results = tools::result_by_index(result);
  PoseHistory poses(dataset.poses().size());
  for (const auto& p : dataset.poses()) poses.push(p);
  const auto& info = dataset.info();
  const int stride = options.params.stride;
  for (size_t i = 0; i < dataset.frames().size(); ++i) {
    const auto pose = poses.at(dataset.frames()[i].stamp_ns, 100000000);
    const auto found = results.find(dataset.frames()[i].index);
    if (!pose || found == results.end()) continue;
    cv::Mat raw = dataset.load_depth(i);
    cv::Mat fused = tools::read_png((fs::path(result) / found->second.fused).string(), CV_16UC1);
    cv::Mat source;
    if (!found->second.source.empty()) source = tools::read_png((fs::path(result) / found->second.source).string(), CV_8UC1);
    const Eigen::Matrix3d r = pose->orientation.normalized().toRotationMatrix();
    for (int v = stride / 2; v < fused.rows; v += stride) {
      for (int u = stride / 2; u < fused.cols; u += stride) {
        const double z = fused.at<uint16_t>(v, u) * info.depth_scale;
        if (z <= 0) continue;
        const Eigen::Vector3d ray((u - info.intrinsics.cx) / info.intrinsics.fx, (v - info.intrinsics.cy) / info.intrinsics.fy, 1.0);
        const Eigen::Vector3d e = pose->position + r * (ray * z);
        auto it = cells.find(tree.coordToKey(e.x(), e.y(), e.z()));
        if (it == cells.end()) continue;
        const bool same = raw.at<uint16_t>(v, u) == fused.at<uint16_t>(v, u);
        const int s = source.empty() ? 0 : source.at<uint8_t>(v, u);
        const int kind = same ? 0 : (s == 1 ? 1 : (s == 2 ? 2 : 3));
        ++it->second.frames[static_cast<int>(dataset.frames()[i].index)][kind];
      }
    }
  }
  for (const auto* score : {&*maps.baseline_score, &*maps.fused_score}) {
    std::printf("%s: glass coverage %.1f %% (%zu of %zu) opaque coverage %.1f %% (%zu of %zu) false occupancy %.3f %% (%zu of %zu)\n",
                score == &*maps.baseline_score ? "baseline" : "fused", 100 * score->glass_coverage(), score->glass_covered,
                score->glass_cells, 100 * score->opaque_coverage(), score->opaque_covered, score->opaque_cells,
                100 * score->false_occupancy(), score->false_occupied, score->occupied);
  }
  std::printf("false cells: %zu\n", cells.size());
  for (const auto& c : maps.baseline.occupied_cells()) {
    const double d = all.distance_to_surface({c.x, c.y, c.z});
    if (d > res) std::printf("baseline false (%6.3f %6.3f %6.3f) d=%.3f%s\n", c.x, c.y, c.z, d, maps.fused.occupied_at(c.x, c.y, c.z) ? " (fused too)" : "");
  }
  for (const auto& [key, c] : cells) {
    std::printf("cell (%6.3f %6.3f %6.3f) d=%.3f nearest '%s'%s%s:", c.x, c.y, c.z, c.distance,
                objects[static_cast<size_t>(c.nearest)].name.c_str(), c.glass ? " GLASS" : "",
                maps.baseline.occupied_at(c.x, c.y, c.z) ? " (baseline too)" : "");
    int totals[4] = {0, 0, 0, 0};
    for (const auto& [f, k] : c.frames) {
      std::printf(" f%d[%d/%d/%d/%d]", f, k[0], k[1], k[2], k[3]);
      for (int j = 0; j < 4; ++j) totals[j] += k[j];
    }
    std::printf("  | raw %d speckle %d map %d other %d\n", totals[0], totals[1], totals[2], totals[3]);
  }
}
