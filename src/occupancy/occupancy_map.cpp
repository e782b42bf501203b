#include "glassfuse/occupancy/occupancy_map.hpp"

#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace glassfuse::occupancy {

std::string validate(const OccupancyParams& p) {
  auto bad = [](const std::string& name, double v, const char* rule) {
    std::ostringstream s;
    s << "occupancy." << name << ": " << v << " " << rule;
    return s.str();
  };
  if (!(p.resolution_m >= 0.005 && p.resolution_m <= 1.0)) return bad("resolution_m", p.resolution_m, "is outside [0.005, 1]");
  if (!(p.max_range_m > p.resolution_m && p.max_range_m <= 100)) return bad("max_range_m", p.max_range_m, "is outside (resolution_m, 100]");
  if (p.stride < 1 || p.stride > 64) return bad("stride", p.stride, "is outside [1, 64]");
  if (p.no_return_stride < p.stride || p.no_return_stride % p.stride != 0 || p.no_return_stride > 256) {
    return bad("no_return_stride", p.no_return_stride, "must be a multiple of stride, at most 256");
  }
  if (!(p.prob_hit > 0.5 && p.prob_hit < 1)) return bad("prob_hit", p.prob_hit, "is outside (0.5, 1)");
  if (!(p.prob_miss > 0 && p.prob_miss < 0.5)) return bad("prob_miss", p.prob_miss, "is outside (0, 0.5)");
  if (!(p.clamp_min > 0 && p.clamp_min < 0.5 && p.clamp_max > 0.5 && p.clamp_max < 1)) {
    return bad("clamp_min", p.clamp_min, "and clamp_max must bracket 0.5 inside (0, 1)");
  }
  return {};
}

struct OccupancyMap::Impl {
  explicit Impl(const OccupancyParams& p) : tree(p.resolution_m) {
    tree.setProbHit(p.prob_hit);
    tree.setProbMiss(p.prob_miss);
    tree.setClampingThresMin(p.clamp_min);
    tree.setClampingThresMax(p.clamp_max);
  }
  octomap::OcTree tree;
  // Per occupied-at-some-time cell: how many glass and opaque returns ended in it. A cell is glass
  // when glass returns are at least as many (a pane's frame and the pane share cells at its rim).
  struct Hits {
    uint32_t glass = 0, opaque = 0;
  };
  std::unordered_map<octomap::OcTreeKey, Hits, octomap::OcTreeKey::KeyHash> hits;
  octomap::Pointcloud cloud;  // reused between frames, as is:
  std::vector<std::pair<octomap::point3d, bool>> ends;  // returns within range, and whether glass

  bool glass(const octomap::OcTreeKey& key) const {
    const auto it = hits.find(key);
    return it != hits.end() && it->second.glass > 0 && it->second.glass >= it->second.opaque;
  }
};

OccupancyMap::OccupancyMap(const OccupancyParams& params) : params_(params) {
  const std::string error = validate(params);
  if (!error.empty()) throw std::invalid_argument(error);
  impl_ = std::make_unique<Impl>(params);
}

OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

IntegrationStats OccupancyMap::integrate(const cv::Mat& depth_m, const cv::Mat& glass_mask,
                                         const CameraIntrinsics& intrinsics, const CameraPose& pose,
                                         const cv::Mat& through_glass_m) {
  const auto start = std::chrono::steady_clock::now();
  if (depth_m.type() != CV_32FC1 || depth_m.empty()) throw std::invalid_argument("occupancy: depth must be CV_32FC1 metres");
  if (!glass_mask.empty() && (glass_mask.type() != CV_8UC1 || glass_mask.size() != depth_m.size())) {
    throw std::invalid_argument("occupancy: glass mask must be CV_8UC1 of the depth's size");
  }
  if (!through_glass_m.empty() && (through_glass_m.type() != CV_32FC1 || through_glass_m.size() != depth_m.size())) {
    throw std::invalid_argument("occupancy: the through-glass depth must be CV_32FC1 of the depth's size");
  }
  if (!(intrinsics.fx > 0 && intrinsics.fy > 0) || !valid_pose(pose)) {
    throw std::invalid_argument("occupancy: intrinsics must be positive and the pose finite");
  }
  IntegrationStats stats;
  const Eigen::Matrix3d rotation = pose.orientation.normalized().toRotationMatrix();
  const Eigen::Vector3d origin = pose.position;
  const double max_range = params_.max_range_m;
  // A ray without a return ends just past the range: OctoMap frees it up to max_range, marks nothing.
  const double beyond = max_range + params_.resolution_m;
  octomap::Pointcloud& cloud = impl_->cloud;
  cloud.clear();
  cloud.reserve(static_cast<size_t>((depth_m.rows / params_.stride + 1) * (depth_m.cols / params_.stride + 1)));
  auto& ends = impl_->ends;
  ends.clear();
  const int first = params_.stride / 2, free_every = params_.no_return_stride / params_.stride;
  for (int v = first, row_index = 0; v < depth_m.rows; v += params_.stride, ++row_index) {
    const float* row = depth_m.ptr<float>(v);
    const uint8_t* glass_row = glass_mask.empty() ? nullptr : glass_mask.ptr<uint8_t>(v);
    const float* behind_row = through_glass_m.empty() || glass_row == nullptr ? nullptr : through_glass_m.ptr<float>(v);
    for (int u = first, column_index = 0; u < depth_m.cols; u += params_.stride, ++column_index) {
      const Eigen::Vector3d ray((u - intrinsics.cx) / intrinsics.fx, (v - intrinsics.cy) / intrinsics.fy, 1.0);
      const float z = row[u];
      Eigen::Vector3d end;
      bool returned = std::isfinite(z) && z > 0;
      if (returned) {
        end = origin + rotation * (ray * static_cast<double>(z));
        if ((end - origin).norm() > max_range) returned = false;
      } else if (params_.free_no_return && row_index % free_every == 0 && column_index % free_every == 0) {
        end = origin + rotation * (ray.normalized() * beyond);
      } else {
        continue;
      }
      const octomap::point3d p(static_cast<float>(end.x()), static_cast<float>(end.y()), static_cast<float>(end.z()));
      cloud.push_back(p);
      ++stats.rays;
      if (returned) {
        const bool glass = glass_row != nullptr && glass_row[u] != 0;
        ends.emplace_back(p, glass);
        ++stats.returns;
        stats.glass_returns += glass ? 1 : 0;
        // What the raw depth saw through the pane, cast as the raw map casts it: a return more than a
        // cell behind the pane (occupied within range, else a free ray to the range), or no return
        // (a free ray to the range on the no-return grid). The fused map is the raw map plus the panes.
        if (glass && behind_row != nullptr) {
          const float behind = behind_row[u];
          const bool behind_return = std::isfinite(behind) && behind > 0.f;
          const bool on_free_grid = params_.free_no_return && row_index % free_every == 0 && column_index % free_every == 0;
          Eigen::Vector3d far = origin + rotation * (ray * static_cast<double>(behind));
          bool occupied = behind_return && behind > z + params_.resolution_m;
          bool cast = occupied;
          // Beyond the range, or no return: a free ray to the full range, thinned to the no-return grid
          // as the raw map's no-return rays are (each costs a cell update per cell it crosses).
          if (occupied && (far - origin).norm() > max_range) occupied = false, cast = on_free_grid;
          if (!behind_return && on_free_grid) cast = true;
          if (cast && !occupied) far = origin + rotation * (ray.normalized() * beyond);
          if (cast) {
            const octomap::point3d q(static_cast<float>(far.x()), static_cast<float>(far.y()), static_cast<float>(far.z()));
            cloud.push_back(q);
            if (occupied) ends.emplace_back(q, false);
            ++stats.through_glass;
          }
        }
      } else {
        ++stats.free_rays;
      }
    }
  }
  const octomap::point3d sensor(static_cast<float>(origin.x()), static_cast<float>(origin.y()), static_cast<float>(origin.z()));
  impl_->tree.insertPointCloud(cloud, sensor, max_range, false, true);
  for (const auto& [p, glass] : ends) {
    auto& h = impl_->hits[impl_->tree.coordToKey(p)];
    ++(glass ? h.glass : h.opaque);
  }
  ++frames_;
  stats.elapsed_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

namespace {

// Every occupied cell of `tree` at the finest resolution, glass as `glass(key)` says.
template <class Glass>
std::vector<OccupiedCell> occupancy_cells_of(const octomap::OcTree& tree, const Glass& glass) {
  const unsigned max_depth = tree.getTreeDepth();
  std::vector<OccupiedCell> cells;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    if (it.getDepth() == max_depth) {
      const auto c = it.getCoordinate();
      cells.push_back({c.x(), c.y(), c.z(), glass(it.getKey())});
      continue;
    }
    // A pruned leaf stands for (2^k)^3 finest cells, all occupied.
    const int n = 1 << (max_depth - it.getDepth());
    const double res = tree.getResolution();
    const auto c = it.getCoordinate();
    const double first = -0.5 * it.getSize() + 0.5 * res;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          const double x = c.x() + first + i * res, y = c.y() + first + j * res, z = c.z() + first + k * res;
          cells.push_back({x, y, z, glass(tree.coordToKey(x, y, z))});
        }
      }
    }
  }
  return cells;
}

}  // namespace

std::vector<OccupiedCell> OccupancyMap::occupied_cells() const {
  return occupancy_cells_of(impl_->tree, [this](const octomap::OcTreeKey& key) { return impl_->glass(key); });
}

std::vector<OccupiedCell> occupied_cells_of_binary(const std::string& data, double resolution) {
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("occupancy: resolution " + std::to_string(resolution) + " is not a positive number");
  }
  octomap::OcTree tree(resolution);
  std::istringstream in(data);
  // Bytes left over, or too few, are not one octree; a few bytes can also read as one pruned leaf of
  // 2^48 cells (found with 3 bytes: 2 minutes, then std::bad_alloc), hence the cap before listing.
  if (!tree.readBinaryData(in) || in.peek() != std::char_traits<char>::eof()) {
    throw std::invalid_argument("occupancy: " + std::to_string(data.size()) + " bytes are not OctoMap binary data of one octree");
  }
  const unsigned max_depth = tree.getTreeDepth();
  double cells = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) cells += std::ldexp(1.0, static_cast<int>(3 * (max_depth - it.getDepth())));
  }
  if (cells > static_cast<double>(kMaxListedCells)) {
    throw std::invalid_argument("occupancy: the octree has " + std::to_string(static_cast<long double>(cells)) +
                                " occupied cells, over the cap of " + std::to_string(kMaxListedCells));
  }
  return occupancy_cells_of(tree, [](const octomap::OcTreeKey&) { return false; });
}

BtFile read_bt_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::string line;
  if (!std::getline(in, line) || line.rfind("# Octomap OcTree binary file", 0) != 0) {
    throw std::runtime_error(path + ": not an OctoMap .bt file (its first line is not '# Octomap OcTree binary file')");
  }
  BtFile bt;
  std::string id;
  while (std::getline(in, line) && line != "data") {
    std::istringstream field(line);
    std::string key;
    field >> key;
    if (key == "id") field >> id;
    if (key == "res") field >> bt.resolution;
  }
  if (line != "data") throw std::runtime_error(path + ": .bt header has no 'data' line");
  if (id != "OcTree") throw std::runtime_error(path + ": .bt tree id '" + id + "', only OcTree is read");
  if (!(bt.resolution > 0) || !std::isfinite(bt.resolution)) throw std::runtime_error(path + ": .bt resolution is not a positive number");
  bt.binary_data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  octomap::OcTree check(bt.resolution);
  std::istringstream data(bt.binary_data);
  if (!check.readBinaryData(data)) throw std::runtime_error(path + ": the .bt data does not read as an octree");
  return bt;
}

size_t OccupancyMap::occupied_count() const {
  const octomap::OcTree& tree = impl_->tree;
  const unsigned max_depth = tree.getTreeDepth();
  size_t count = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) count += size_t{1} << (3 * (max_depth - it.getDepth()));  // a pruned leaf: (2^k)^3
  }
  return count;
}

bool OccupancyMap::occupied_at(double x, double y, double z) const {
  const octomap::OcTreeNode* node = impl_->tree.search(x, y, z);
  return node != nullptr && impl_->tree.isNodeOccupied(node);
}

const octomap::OcTree& OccupancyMap::tree() const { return impl_->tree; }

// OctoMap's writeBinaryConst() byte for byte (its header, then writeBinaryData), written here because
// Debian's liboctomap is built with its debug output on: writeBinaryConst printed a stray " done."
// on stderr for every .bt (in the middle of map's progress bar and mapper's status lines).
std::string OccupancyMap::bt_file() const {
  const octomap::OcTree& tree = impl_->tree;
  std::ostringstream out;
  out << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
      << "id " << tree.getTreeType() << "\nsize " << tree.size() << "\nres " << tree.getResolution() << "\ndata\n";
  if (!tree.writeBinaryData(out)) throw std::runtime_error("occupancy: OctoMap could not serialise the tree");
  return out.str();
}

std::string OccupancyMap::binary_data() const {
  std::ostringstream out;
  if (!impl_->tree.writeBinaryData(out)) throw std::runtime_error("occupancy: OctoMap could not serialise the tree");
  return out.str();
}

void OccupancyMap::clear() {
  impl_->tree.clear();
  impl_->hits.clear();
  frames_ = 0;
}

}  // namespace glassfuse::occupancy
