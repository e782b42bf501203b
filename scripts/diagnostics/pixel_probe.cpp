// pixel_probe DATASET FRAME U V : raw depth around a pixel, the truth, what the ray hits
#include <cstdio>
#include <filesystem>
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/scene_file.hpp"
#include "glassfuse/sim/geometry.hpp"
using namespace glassfuse;
int main(int argc, char** argv) {
  const io::Dataset ds = io::Dataset::open(argv[1]);
  const size_t f = std::atoi(argv[2]);
  const int u = std::atoi(argv[3]), v = std::atoi(argv[4]);
  const cv::Mat d = ds.load_depth(f), g = ds.load_gt_mask(f), gd = ds.load_gt_depth_mm(f);
  for (int y = v - 16; y <= v + 16; y += 4) {
    for (int x = u - 24; x <= u + 24; x += 4) std::printf("%5d", d.at<uint16_t>(y, x));
    std::printf("\n");
  }
  std::printf("gt %d gt_depth %d\n", g.at<uint8_t>(v, u), gd.at<uint16_t>(v, u));
  const auto objects = io::read_scene((std::filesystem::path(argv[1]) / "scene.yaml").string());
  sim::SceneGeometry geo(objects);
  const auto& p = ds.poses()[f];
  const auto& k = ds.info().intrinsics;
  const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
  const Eigen::Vector3d dir = p.orientation.normalized().toRotationMatrix() * ray;
  double t = 1e-6;
  for (int i = 0; i < 3; ++i) {
    sim::Hit h;
    if (!geo.intersect(p.position, dir, t, false, h)) break;
    std::printf("hit %s at depth %.3f sticker %d normal (%.2f %.2f %.2f)\n", objects[h.object].name.c_str(), h.t, h.sticker, h.normal.x(), h.normal.y(), h.normal.z());
    t = h.t + 1e-4;
  }
  std::printf("pose (%.2f %.2f %.2f)\n", p.position.x(), p.position.y(), p.position.z());
}
