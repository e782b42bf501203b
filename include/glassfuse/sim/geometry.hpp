#pragma once
// Ray casting against the scene's rectangles and boxes.
#include <Eigen/Geometry>
#include <vector>

#include "glassfuse/sim/scenario.hpp"

namespace glassfuse::sim {

Eigen::Matrix3d rotation(double yaw_deg, double pitch_deg, double roll_deg = 0);

struct Hit {
  double t = 0;                 // ray parameter: X = origin + t * direction
  int object = -1;
  Eigen::Vector3d normal;       // unit
  bool sticker = false;         // hit a sticker on glass (opaque)
};

// Precomputed frame of one object.
struct Primitive {
  SceneObject object;
  Eigen::Matrix3d axes;         // columns: right, down, normal (rectangles)
  Eigen::Vector3d min_corner, max_corner;  // boxes
  // The same frame as plain doubles for the ray loop: every pixel tests every object, and
  // without inlining (sanitizer builds) Eigen's expression templates cost ~20x there.
  double right[3], down[3], normal[3], centre[3], half_size[2], min_c[3], max_c[3];
};

class SceneGeometry {
 public:
  explicit SceneGeometry(const std::vector<SceneObject>& objects);

  // Nearest hit of any object with t > t_min; glass can be skipped to see what lies behind it.
  bool intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min, bool skip_glass,
                 Hit& hit) const;
  const std::vector<Primitive>& primitives() const { return primitives_; }

  // The pane-local coordinates (right, down) of a world point on rectangle `index`.
  Eigen::Vector2d local(int index, const Eigen::Vector3d& point) const;
  bool on_sticker(int index, const Eigen::Vector2d& local) const;
  bool inside(int index, const Eigen::Vector2d& local) const;

 private:
  std::vector<Primitive> primitives_;
};

}  // namespace glassfuse::sim
