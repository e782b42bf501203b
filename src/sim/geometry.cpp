#include "glassfuse/sim/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace glassfuse::sim {

Eigen::Matrix3d rotation(double yaw_deg, double pitch_deg, double roll_deg) {
  const double yaw = yaw_deg * M_PI / 180.0, pitch = pitch_deg * M_PI / 180.0, roll = roll_deg * M_PI / 180.0;
  // Camera axes: x right, y down, z forward. Yaw about y (positive turns right), then pitch about
  // x (positive looks up, i.e. towards -y), then roll about the optical axis z (positive turns x
  // towards y: the right side down, as a quadrotor banks into a right turn).
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d rx = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return ry * rx * rz;
}

SceneGeometry::SceneGeometry(const std::vector<SceneObject>& objects) {
  for (const SceneObject& object : objects) {
    Primitive p;
    p.object = object;
    p.axes = rotation(object.yaw_deg, object.pitch_deg);
    p.min_corner = object.centre - object.size / 2;
    p.max_corner = object.centre + object.size / 2;
    for (int a = 0; a < 3; ++a) {
      p.right[a] = p.axes(a, 0);
      p.down[a] = p.axes(a, 1);
      p.normal[a] = p.axes(a, 2);
      p.centre[a] = object.centre[a];
      p.min_c[a] = p.min_corner[a];
      p.max_c[a] = p.max_corner[a];
    }
    p.half_size[0] = object.size.x() / 2;
    p.half_size[1] = object.size.y() / 2;
    primitives_.push_back(p);
  }
}

Eigen::Vector2d SceneGeometry::local(int index, const Eigen::Vector3d& point) const {
  const Primitive& p = primitives_[static_cast<size_t>(index)];
  const Eigen::Vector3d offset = point - p.object.centre;
  return {p.axes.col(0).dot(offset), p.axes.col(1).dot(offset)};
}

bool SceneGeometry::inside(int index, const Eigen::Vector2d& l) const {
  const auto& size = primitives_[static_cast<size_t>(index)].object.size;
  return std::abs(l.x()) <= size.x() / 2 && std::abs(l.y()) <= size.y() / 2;
}

bool SceneGeometry::on_sticker(int index, const Eigen::Vector2d& l) const {
  for (const Sticker& s : primitives_[static_cast<size_t>(index)].object.stickers) {
    if (std::abs(l.x() - s.centre.x()) <= s.size.x() / 2 && std::abs(l.y() - s.centre.y()) <= s.size.y() / 2) return true;
  }
  return false;
}

namespace {
// Forced inline: the sanitizer build does not inline it by itself, and it runs ~10 times per pixel.
__attribute__((always_inline)) inline double geometry_dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

bool SceneGeometry::intersect(const Eigen::Vector3d& origin_vec, const Eigen::Vector3d& direction_vec, double t_min,
                              bool skip_glass, Hit& hit) const {
  const double origin[3] = {origin_vec.x(), origin_vec.y(), origin_vec.z()};
  const double direction[3] = {direction_vec.x(), direction_vec.y(), direction_vec.z()};
  hit.object = -1;
  double best = std::numeric_limits<double>::infinity();
  int best_axis = 0;
  double best_local[2] = {0, 0};
  for (size_t i = 0; i < primitives_.size(); ++i) {
    const Primitive& p = primitives_[i];
    if (skip_glass && p.object.material == Material::kGlass) continue;
    if (p.object.kind == SceneObject::Kind::kRectangle) {
      const double denominator = geometry_dot(p.normal, direction);
      if (std::abs(denominator) < 1e-12) continue;
      const double to_centre[3] = {p.centre[0] - origin[0], p.centre[1] - origin[1], p.centre[2] - origin[2]};
      const double t = geometry_dot(p.normal, to_centre) / denominator;
      if (t <= t_min || t >= best) continue;
      double offset[3];
      for (int a = 0; a < 3; ++a) offset[a] = (origin[a] + t * direction[a]) - p.centre[a];
      const double lx = geometry_dot(p.right, offset), ly = geometry_dot(p.down, offset);
      if (!(std::abs(lx) <= p.half_size[0] && std::abs(ly) <= p.half_size[1])) continue;
      best = t;
      hit.object = static_cast<int>(i);
      best_local[0] = lx;
      best_local[1] = ly;
    } else {
      // Slabs.
      double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
      int axis0 = 0;
      bool miss = false;
      for (int a = 0; a < 3 && !miss; ++a) {
        if (std::abs(direction[a]) < 1e-12) {
          miss = origin[a] < p.min_c[a] || origin[a] > p.max_c[a];
          continue;
        }
        double near = (p.min_c[a] - origin[a]) / direction[a];
        double far = (p.max_c[a] - origin[a]) / direction[a];
        if (near > far) std::swap(near, far);
        if (near > t0) {
          t0 = near;
          axis0 = a;
        }
        t1 = std::min(t1, far);
        miss = t0 > t1;
      }
      if (miss || t0 <= t_min || t0 >= best) continue;
      best = t0;
      hit.object = static_cast<int>(i);
      best_axis = axis0;
    }
  }
  if (hit.object < 0 || !std::isfinite(best)) return false;
  // The winner's normal and sticker once, not for every nearer-so-far object.
  const Primitive& p = primitives_[static_cast<size_t>(hit.object)];
  hit.t = best;
  if (p.object.kind == SceneObject::Kind::kRectangle) {
    hit.normal = p.axes.col(2);
    hit.sticker = p.object.material == Material::kGlass &&
                  on_sticker(hit.object, Eigen::Vector2d(best_local[0], best_local[1]));
  } else {
    hit.normal = Eigen::Vector3d::Zero();
    hit.normal[best_axis] = 1.0;
    hit.sticker = false;
  }
  return true;
}

}  // namespace glassfuse::sim
