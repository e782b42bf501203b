#pragma once
// An OctoMap octree built from depth frames with camera poses: free space along each pixel's ray,
// occupied at its return; cells that a glass pixel (the fused mask) made occupied are remembered as
// glass, so a map can show and score the glass apart from opaque surfaces. No DDS, no file formats
// beyond OctoMap's own .bt.
#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "glassfuse/depth_image.hpp"
#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/occupancy/occupancy_parameters.hpp"

namespace octomap {
class OcTree;
}

namespace glassfuse::occupancy {

struct IntegrationStats {
  size_t rays = 0;          // pixels cast (after the strides)
  size_t returns = 0;       // rays ending in an occupied cell
  size_t glass_returns = 0; // of those, glass pixels
  size_t free_rays = 0;     // rays that only free space (no return, or beyond max_range_m)
  size_t through_glass = 0; // glass pixels whose raw ray behind the pane was cast too (a return or a free ray)
  double elapsed_us = 0;
};

// A cell centre in the world frame, and whether glass made it occupied.
struct OccupiedCell {
  double x = 0, y = 0, z = 0;
  bool glass = false;
};

class OccupancyMap {
 public:
  // Throws std::invalid_argument for invalid parameters (validate()).
  explicit OccupancyMap(const OccupancyParams& params = {});
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;

  // `depth_m`: CV_32FC1 metres along the optical axis (0 or non-finite = no return). `glass_mask`:
  // CV_8UC1 of the same size (non-zero = glass) or empty. `pose`: camera to world, camera axes x
  // right, y down, z forward. Throws std::invalid_argument for a wrong type or size.
  // `through_glass_m` (optional, CV_32FC1 metres of the same size): what the ToF measured at each
  // pixel, i.e. the raw frame of a fused one. Where a glass pixel's raw return lies behind the pane,
  // the light passed through the pane: that ray also frees the space behind the pane up to the raw
  // return and marks the return occupied (the pane's cell stays occupied), as the raw map would; a raw
  // return beyond max_range_m, or none, frees up to the range on the no-return grid, likewise. Without
  // it a filled pane hides everything behind it from later frames, and a stray return there (a mixed
  // pixel at the rim of the opening) is never freed again (docs/mapping.md, "Where it fails").
  IntegrationStats integrate(const cv::Mat& depth_m, const cv::Mat& glass_mask, const CameraIntrinsics& intrinsics,
                             const CameraPose& pose, const cv::Mat& through_glass_m = cv::Mat());

  const OccupancyParams& parameters() const { return params_; }
  size_t frames() const { return frames_; }
  // Occupied leaves at the finest resolution (probability above OctoMap's occupancy threshold).
  std::vector<OccupiedCell> occupied_cells() const;
  // How many finest cells occupied_cells() would list, without listing them.
  size_t occupied_count() const;
  bool occupied_at(double x, double y, double z) const;
  const octomap::OcTree& tree() const;
  // OctoMap's compact binary file (.bt, octovis opens it), as bytes: the caller writes it atomically.
  std::string bt_file() const;
  // The octree as OctoMap serialises it (octomap_msgs/Octomap's `data` with binary = true).
  std::string binary_data() const;
  void clear();

 private:
  struct Impl;
  OccupancyParams params_;
  size_t frames_ = 0;
  std::unique_ptr<Impl> impl_;
};

// The occupied cells, at the finest resolution, of OctoMap binary data (OcTree::writeBinaryData: a
// map's binary_data(), octomap_msgs/Octomap's `data`, the body of a .bt file) of leaf size
// `resolution`; `glass` is false (the data keeps no glass flags). std::invalid_argument if it does
// not read as one octree (bytes left over included) or has more than kMaxListedCells occupied cells
// (a message's few bytes can claim 2^48 of them).
constexpr size_t kMaxListedCells = 1000000;  // 40 MB of CUBE_LIST points and colours
std::vector<OccupiedCell> occupied_cells_of_binary(const std::string& data, double resolution);

// A .bt file (what bt_file() and `map --out` write, octovis opens): its leaf size and binary data,
// checked to read as an OcTree; std::runtime_error naming the file otherwise.
struct BtFile {
  double resolution = 0;
  std::string binary_data;
};
BtFile read_bt_file(const std::string& path);

}  // namespace glassfuse::occupancy
