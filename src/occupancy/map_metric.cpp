#include "glassfuse/occupancy/map_metric.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "glassfuse/occupancy/occupancy_map.hpp"
#include "glassfuse/sim/geometry.hpp"

namespace glassfuse::occupancy {

namespace {

struct SurfaceCell {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // mean of the samples in the cell (on the surface)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  int samples = 0, glass_samples = 0;
  bool seen = false;
  bool glass() const { return glass_samples * 2 >= samples; }
};

// A rectangle's or box face's samples: centre, in-plane axes and half sizes.
struct Face {
  Eigen::Vector3d centre, a, b, normal;
  double half_a, half_b;
  bool glass;
};

std::vector<Face> faces_of(const sim::Primitive& p) {
  const bool glass = p.object.material == sim::Material::kGlass;
  if (p.object.kind == sim::SceneObject::Kind::kRectangle) {
    return {{p.object.centre, p.axes.col(0), p.axes.col(1), p.axes.col(2), 0.5 * p.object.size.x(),
             0.5 * p.object.size.y(), glass}};
  }
  std::vector<Face> faces;
  const Eigen::Vector3d c = 0.5 * (p.min_corner + p.max_corner), h = 0.5 * (p.max_corner - p.min_corner);
  for (int axis = 0; axis < 3; ++axis) {
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    for (double side : {-1.0, 1.0}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = side;
      faces.push_back({c + side * h[axis] * n.cwiseAbs(), Eigen::Vector3d::Unit(i), Eigen::Vector3d::Unit(j), n, h[i], h[j],
                       glass});
    }
  }
  return faces;
}

}  // namespace

struct SurfaceReference::Impl {
  Impl(const std::vector<sim::SceneObject>& objects, double res, double max_incidence_deg)
      : geometry(objects), keys(res), resolution(res), cos_incidence(std::cos(max_incidence_deg * M_PI / 180.0)) {}

  sim::SceneGeometry geometry;
  octomap::OcTree keys;  // only for its key arithmetic: never holds a node
  double resolution;
  double cos_incidence;
  std::vector<Face> faces;
  std::unordered_map<octomap::OcTreeKey, SurfaceCell, octomap::OcTreeKey::KeyHash> cells;
};

SurfaceReference::SurfaceReference(const std::vector<sim::SceneObject>& objects, double resolution_m,
                                   double max_incidence_deg)
    : impl_(std::make_unique<Impl>(objects, resolution_m, max_incidence_deg)) {
  const double step = 0.5 * resolution_m;
  for (const auto& primitive : impl_->geometry.primitives()) {
    for (const Face& f : faces_of(primitive)) impl_->faces.push_back(f);
  }
  for (const Face& f : impl_->faces) {
    const int na = std::max(1, static_cast<int>(std::ceil(2 * f.half_a / step))),
              nb = std::max(1, static_cast<int>(std::ceil(2 * f.half_b / step)));
    for (int i = 0; i < na; ++i) {
      for (int j = 0; j < nb; ++j) {
        const Eigen::Vector3d p = f.centre + (-f.half_a + (i + 0.5) * 2 * f.half_a / na) * f.a +
                                  (-f.half_b + (j + 0.5) * 2 * f.half_b / nb) * f.b;
        SurfaceCell& cell = impl_->cells[impl_->keys.coordToKey(p.x(), p.y(), p.z())];
        cell.point = (cell.point * cell.samples + p) / (cell.samples + 1);
        cell.normal = f.normal;
        ++cell.samples;
        cell.glass_samples += f.glass ? 1 : 0;
      }
    }
  }
}

SurfaceReference::~SurfaceReference() = default;

void SurfaceReference::observe(const CameraIntrinsics& k, int width, int height, const CameraPose& pose,
                               double max_range_m) {
  const Eigen::Matrix3d world_to_camera = pose.orientation.normalized().toRotationMatrix().transpose();
  for (auto& [key, cell] : impl_->cells) {
    if (cell.seen) continue;
    const Eigen::Vector3d offset = cell.point - pose.position;
    const double range = offset.norm();
    if (range > max_range_m || range < 1e-3) continue;
    const Eigen::Vector3d c = world_to_camera * offset;
    if (c.z() <= 0) continue;
    const double u = k.fx * c.x() / c.z() + k.cx, v = k.fy * c.y() / c.z() + k.cy;
    if (u < 0 || v < 0 || u >= width || v >= height) continue;
    const Eigen::Vector3d direction = offset / range;
    if (std::abs(direction.dot(cell.normal)) < impl_->cos_incidence) continue;
    sim::Hit hit;
    // Seen when nothing lies in front of it by more than a cell.
    if (impl_->geometry.intersect(pose.position, direction, 1e-4, false, hit) && hit.t < range - impl_->resolution) continue;
    cell.seen = true;
  }
}

size_t SurfaceReference::seen_cells() const {
  return static_cast<size_t>(std::count_if(impl_->cells.begin(), impl_->cells.end(), [](const auto& c) { return c.second.seen; }));
}

double SurfaceReference::distance_to_surface(const Eigen::Vector3d& point) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Face& f : impl_->faces) {
    const Eigen::Vector3d d = point - f.centre;
    const double a = std::clamp(d.dot(f.a), -f.half_a, f.half_a), b = std::clamp(d.dot(f.b), -f.half_b, f.half_b);
    best = std::min(best, (d - a * f.a - b * f.b).norm());
  }
  return best;
}

MapScore SurfaceReference::score(const OccupancyMap& map) const {
  MapScore s;
  const double res = impl_->resolution;
  for (const auto& [key, cell] : impl_->cells) {
    if (!cell.seen) continue;
    // The surface may lie on a cell boundary: its cell or the next one along the normal holds it.
    const octomap::point3d centre = impl_->keys.keyToCoord(key);
    const Eigen::Vector3d c(centre.x(), centre.y(), centre.z());
    bool covered = false;
    for (double side : {0.0, -1.0, 1.0}) {
      const Eigen::Vector3d q = c + side * res * cell.normal;
      if (map.occupied_at(q.x(), q.y(), q.z())) {
        covered = true;
        break;
      }
    }
    if (cell.glass()) {
      ++s.glass_cells;
      s.glass_covered += covered ? 1 : 0;
    } else {
      ++s.opaque_cells;
      s.opaque_covered += covered ? 1 : 0;
    }
  }
  for (const auto& cell : map.occupied_cells()) {
    ++s.occupied;
    if (distance_to_surface({cell.x, cell.y, cell.z}) > res) ++s.false_occupied;
  }
  return s;
}

}  // namespace glassfuse::occupancy
