#pragma once
// Scores an occupancy map against the scene's true surfaces (docs/mapping.md, "The map metric"):
// - glass coverage: of the glass surface cells the camera saw, the fraction occupied in the map;
// - opaque coverage: the same for opaque surfaces;
// - false occupancy: occupied cells farther than one cell from any surface.
// "Saw": the cell's surface point lay in a frame's image, within the ToF range, at less than
// `max_incidence_deg` from the surface normal, with no surface in front of it (ray cast against the
// scene). Glass is seen like any surface here: the question is whether the map holds it.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "glassfuse/depth_image.hpp"
#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/sim/scenario.hpp"

namespace glassfuse::occupancy {

class OccupancyMap;

struct MapScore {
  size_t glass_cells = 0, glass_covered = 0;    // seen glass surface cells, and those occupied
  size_t opaque_cells = 0, opaque_covered = 0;
  size_t occupied = 0, false_occupied = 0;      // occupied map cells, and those off every surface
  double glass_coverage() const { return glass_cells ? static_cast<double>(glass_covered) / glass_cells : 0.0; }
  double opaque_coverage() const { return opaque_cells ? static_cast<double>(opaque_covered) / opaque_cells : 0.0; }
  double false_occupancy() const { return occupied ? static_cast<double>(false_occupied) / occupied : 0.0; }
};

class SurfaceReference {
 public:
  // Samples every surface at half the resolution; cells are OctoMap's at `resolution_m`.
  SurfaceReference(const std::vector<sim::SceneObject>& objects, double resolution_m, double max_incidence_deg = 75.0);
  ~SurfaceReference();

  // Marks the surface cells a camera with these intrinsics and image size sees from `pose`.
  void observe(const CameraIntrinsics& intrinsics, int width, int height, const CameraPose& pose, double max_range_m);
  size_t seen_cells() const;
  MapScore score(const OccupancyMap& map) const;
  // Distance from a point to the nearest surface, m.
  double distance_to_surface(const Eigen::Vector3d& point) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse::occupancy
