// Map diagnostic (scripts/diagnostics/build): per frame, the glass pixels the result misses and why (pane map state per scene pane).
// usage: recall_causes DATASET PRESET
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/scene_file.hpp"
#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/map/map_stage.hpp"
#include "glassfuse/occupancy/map_metric.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/pipeline_parameters.hpp"
#include "glassfuse/sim/geometry.hpp"
#include "glassfuse/tools/dataset_feed.hpp"

using namespace glassfuse;
namespace fs = std::filesystem;

enum Cause { kNoPane, kTentative, kDropped, kOutsidePolygon, kBlocked, kAtReturn, kFar, kOtherInside, kNoPoseC, kCauses };
const char* names[] = {"never_observed", "tentative", "dropped", "outside_polygon", "blocked_in_front", "return_at_pane", "beyond_max_depth", "inside_unfilled", "no_pose"};

int main(int argc, char** argv) {
  const io::Dataset dataset = io::Dataset::open(argv[1]);
  PipelineParameters params = make_preset(argv[2]);
  const int verbose = argc > 3 ? std::atoi(argv[3]) : 0;
  const auto objects = io::read_scene((fs::path(dataset.dir()) / "scene.yaml").string());
  sim::SceneGeometry geometry(objects);
  std::vector<std::unique_ptr<occupancy::SurfaceReference>> each;
  for (const auto& o : objects) each.push_back(std::make_unique<occupancy::SurfaceReference>(std::vector<sim::SceneObject>{o}, 0.05));
  Pipeline pipeline(params);
  MapStage map(params.map);
  PoseHistory poses;
  size_t next_pose = 0;
  tools::DatasetFeed feed(dataset);
  const auto& k = dataset.info().intrinsics;
  long total_gt = 0, total_hit = 0, speckle_hit = 0, map_hit = 0;
  long causes[kCauses] = {0};
  std::map<int, std::set<uint32_t>> ever_confirmed;  // object -> pane ids confirmed once
  const int step = 2;
  for (size_t i = 0; i < dataset.frames().size(); ++i) {
    const auto& f = dataset.frames()[i];
    const DepthFrameView frame = feed.frame(i);
    while (next_pose < dataset.poses().size() && dataset.poses()[next_pose].stamp_ns <= f.stamp_ns) poses.push(dataset.poses()[next_pose++]);
    const PipelineResult& speckle = pipeline.process(frame, feed.sonar_at(frame.stamp_ns));
    cv::Mat speckle_mask = speckle.mask.clone();
    const auto pose = poses.at(frame.stamp_ns, static_cast<int64_t>(params.map.max_pose_age_s * 1e9));
    const PipelineResult& result = map.apply(speckle, pipeline.filtered_metres(), k, frame.stamp_ns, pose);
    const cv::Mat& metric = pipeline.filtered_metres();
    const cv::Mat gt = dataset.load_gt_mask(i);
    // Which scene object each confirmed/tentative pane lies on (its polygon's centroid).
    std::map<uint32_t, int> pane_object;
    for (const auto& p : map.map().panes()) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      auto w = p.outline_world();
      for (auto& x : w) c += x;
      c /= std::max<size_t>(1, w.size());
      int best = -1;
      double bd = 1e9;
      for (size_t o = 0; o < objects.size(); ++o) {
        if (objects[o].material != sim::Material::kGlass) continue;
        double d = each[o]->distance_to_surface(c);
        if (d < bd) bd = d, best = static_cast<int>(o);
      }
      pane_object[p.id] = best;
      if (p.confirmed) ever_confirmed[best].insert(p.id);
    }
    long frame_causes[kCauses] = {0};
    long frame_gt = 0, frame_hit = 0;
    std::map<int, long> missed_by_object;
    const Eigen::Matrix3d r = pose ? pose->orientation.normalized().toRotationMatrix() : Eigen::Matrix3d::Identity();
    for (int v = 0; v < gt.rows; v += step) {
      for (int u = 0; u < gt.cols; u += step) {
        if (gt.at<uint8_t>(v, u) == 0) continue;
        ++frame_gt;
        if (result.mask.at<uint8_t>(v, u) != 0) {
          ++frame_hit;
          if (speckle_mask.at<uint8_t>(v, u)) ++speckle_hit; else ++map_hit;
          continue;
        }
        if (!pose) { ++frame_causes[kNoPoseC]; continue; }
        const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d d = r * ray;
        sim::Hit hit;
        if (!geometry.intersect(pose->position, d, 1e-6, false, hit)) continue;
        const Eigen::Vector3d x = pose->position + hit.t * d;
        const int object = hit.object;
        ++missed_by_object[object];
        // A pane of the map containing x?
        const MapPane* inside = nullptr;
        const MapPane* on_object = nullptr;
        const MapPane* tentative = nullptr;
        for (const auto& p : map.map().panes()) {
          const bool same = pane_object[p.id] == object;
          if (!p.confirmed) { if (same) tentative = &p; continue; }
          if (same) on_object = &p;
          const Eigen::Vector3d q = x - p.origin;
          const Eigen::Vector2d a(q.dot(p.axis_u), q.dot(p.axis_v));
          bool in = p.polygon.size() >= 3;
          for (size_t j = 0; j < p.polygon.size() && in; ++j) {
            const auto& s = p.polygon[j];
            const auto& e = p.polygon[(j + 1) % p.polygon.size()];
            if ((e - s).x() * (a - s).y() - (e - s).y() * (a - s).x() < 0) in = false;
          }
          if (in && std::abs(p.normal.dot(x) - p.offset) < 0.3) inside = &p;
        }
        Cause c;
        if (inside) {
          const Eigen::Vector3d n = r.transpose() * inside->normal;
          const double off = inside->offset - inside->normal.dot(pose->position);
          const double z = off / n.dot(ray);
          const float m = metric.at<float>(v, u);
          if (!(z > 0 && z <= params.map.max_depth_m)) c = kFar;
          else if (m > 0 && m < z - params.map.depth_margin_m) c = kBlocked;
          else if (m > 0 && m <= z + params.map.depth_margin_m) c = kAtReturn;
          else c = kOtherInside;  // inside a polygon, nothing in front, yet unfilled: polygon edge rounding
        } else if (on_object) c = kOutsidePolygon;
        else if (tentative) c = kTentative;
        else if (ever_confirmed.count(object)) c = kDropped;
        else c = kNoPane;
        ++frame_causes[c];
      }
    }
    total_gt += frame_gt;
    total_hit += frame_hit;
    for (int c = 0; c < kCauses; ++c) causes[c] += frame_causes[c];
    if (verbose && frame_gt > frame_hit) {
      std::printf("frame %3zu gt %6ld hit %6ld miss %6ld speckles %zu panes %zu/%zu:", i, frame_gt, frame_hit, frame_gt - frame_hit,
                  speckle.detections.size(), map.map().confirmed_count(), map.map().panes().size());
      for (int c = 0; c < kCauses; ++c) if (frame_causes[c]) std::printf(" %s=%ld", names[c], frame_causes[c]);
      std::printf(" |");
      for (auto& [o, n] : missed_by_object) std::printf(" %s:%ld", objects[o].name.c_str(), n);
      std::printf("\n");
    }
  }
  std::printf("gt %ld hit %ld (%.1f %%; speckle %ld, map %ld) missed %ld\n", total_gt, total_hit, 100.0 * total_hit / total_gt,
              speckle_hit, map_hit, total_gt - total_hit);
  for (int c = 0; c < kCauses; ++c) std::printf("  %-18s %7ld  %5.1f %% of glass\n", names[c], causes[c], 100.0 * causes[c] / total_gt);
  std::printf("map counters: created %lu merged %lu confirmed %lu dropped %lu expired %lu evicted %lu refused %lu\n",
              (unsigned long)map.map().counters().created, (unsigned long)map.map().counters().merged, (unsigned long)map.map().counters().confirmed,
              (unsigned long)map.map().counters().dropped_contradicted, (unsigned long)map.map().counters().expired_tentative,
              (unsigned long)map.map().counters().evicted, (unsigned long)map.map().counters().refused_observations);
}
