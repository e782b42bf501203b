#include "glassfuse/sim/geometry.hpp"

#include <cmath>
#include <limits>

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

bool SceneGeometry::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                              bool skip_glass, Hit& hit) const {
  hit.object = -1;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < primitives_.size(); ++i) {
    const Primitive& p = primitives_[i];
    if (skip_glass && p.object.material == Material::kGlass) continue;
    if (p.object.kind == SceneObject::Kind::kRectangle) {
      const Eigen::Vector3d n = p.axes.col(2);
      const double denominator = n.dot(direction);
      if (std::abs(denominator) < 1e-12) continue;
      const double t = n.dot(p.object.centre - origin) / denominator;
      if (t <= t_min || t >= best) continue;
      const Eigen::Vector2d l = local(static_cast<int>(i), origin + t * direction);
      if (!inside(static_cast<int>(i), l)) continue;
      best = t;
      hit.t = t;
      hit.object = static_cast<int>(i);
      hit.normal = n;
      hit.sticker = p.object.material == Material::kGlass && on_sticker(static_cast<int>(i), l);
    } else {
      // Slabs.
      double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
      int axis0 = 0;
      bool miss = false;
      for (int a = 0; a < 3 && !miss; ++a) {
        if (std::abs(direction[a]) < 1e-12) {
          miss = origin[a] < p.min_corner[a] || origin[a] > p.max_corner[a];
          continue;
        }
        double near = (p.min_corner[a] - origin[a]) / direction[a];
        double far = (p.max_corner[a] - origin[a]) / direction[a];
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
      hit.t = t0;
      hit.object = static_cast<int>(i);
      hit.normal = Eigen::Vector3d::Zero();
      hit.normal[axis0] = 1.0;
      hit.sticker = false;
    }
  }
  return hit.object >= 0 && std::isfinite(best);
}

}  // namespace glassfuse::sim
