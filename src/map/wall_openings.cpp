#include "glassfuse/map/wall_openings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "glassfuse/mat_buffer.hpp"
#include "glassfuse/simd_clones.hpp"

namespace glassfuse {

namespace {

// What one cell's sample shows of the plane.
enum Cell : uint8_t {
  kSeenThrough = 0,  // the ray meets the plane in range; no return at or before it
  kWall = 1,         // a return at the plane's depth
  kInFront = 2,      // a return before the plane: something stands in front of the wall
  kOutside = 3,      // the plane is behind the camera, beyond range, or seen too obliquely
  kFlush = 4,        // kWall within ToF noise of the plane: a surface lying in it, not crossing it
};

// A surface lying in the plane (a wall, a sill, a frame) stays within the ToF's noise of it, about
// 1 % of the depth; a floor that runs under a doorway crosses the plane along the threshold, and
// its returns leave that band within a cell or two. Only flush returns close an opening.
constexpr double kFlushMinM = 0.03, kFlushFraction = 0.01;
constexpr int kClosingCells = 2;  // flush cells in a row that close a column above and below
// A window whose head is out of view shares its sill with a pane of the wall within this: the map's
// outline lies half a cell inside the pane's edge and carries the poses' error.
constexpr double kSillMatchM = 0.1;

bool is_wall(uint8_t cell) { return cell == kWall || cell == kFlush; }

// The rim: a candidate's 4-neighbours outside it, counted per (candidate cell, neighbour) pair.
void add_to_rim(uint8_t cell, int& wall, int& other) {
  if (is_wall(cell)) ++wall;
  else ++other;
}
// Seen (not all image border) and the wall's share at least `fraction`.
bool enclosed(int wall, int other, double fraction) { return wall > 0 && wall >= fraction * (wall + other); }

// One grid row's view of the plane: normal . ray = nx * ray_x + b along it.
struct RowPlane {
  float nx, b, ray_yy, offset, max_depth, cos2, margin, flush_min, flush_fraction;
};

// Classifies one grid row of samples into `out` (Cell codes); returns its flush cells. Branch-free
// in 32-bit lanes (`code`: scratch of `cols`), so GCC vectorises it; packed to bytes after.
GLASSFUSE_SIMD_CLONES int classify_row(const float* __restrict r, const float* __restrict rx, int32_t* __restrict code,
                                       uint8_t* __restrict out, int cols, const RowPlane p) {
  int flush_cells = 0;
  for (int gx = 0; gx < cols; ++gx) {
    const float along = p.nx * rx[gx] + p.b;  // normal . ray; the depth along the optical axis is offset / along
    const float z = p.offset / along;
    const int usable = (along > 0.f) & (z <= p.max_depth) & (along * along >= p.cos2 * (rx[gx] * rx[gx] + p.ray_yy));
    // Glass already in the mask (a negative sample: minus the glass's depth) is seen through
    // where it lies at or beyond this plane and stands before it otherwise: a pane before a
    // wall is no hole in that wall.
    const int is_glass = r[gx] < 0.f;
    const float depth = std::abs(r[gx]);
    const int seen_return = (depth > 0.f ? 0 : 1) | (depth > z + p.margin);
    const int seen = is_glass * (depth >= z - p.margin) + (1 - is_glass) * seen_return;
    const int front = (1 - seen) * (depth < z - p.margin);
    const int flush = (1 - is_glass) * (std::abs(depth - z) <= std::max(p.flush_min, p.flush_fraction * z));
    const int at_plane = (1 - seen) * (1 - front);
    const int cell = seen * kSeenThrough + front * kInFront + at_plane * (flush * kFlush + (1 - flush) * kWall);
    code[gx] = usable * cell + (1 - usable) * kOutside;
    flush_cells += usable * at_plane * flush;
  }
  for (int gx = 0; gx < cols; ++gx) out[gx] = static_cast<uint8_t>(code[gx]);
  return flush_cells;
}

}  // namespace

bool WallOpeningFinder::classify(const cv::Mat& samples, const Eigen::Vector3d& normal, double offset,
                                 const CameraIntrinsics& k, const WallOpeningParams& params) {
  const int rows = samples.rows, cols = samples.cols;
  // Where the plane lies in range, normal . ray >= offset / max_depth: linear in the pixel, so if
  // no corner of the image reaches it no pixel does (most walls of a map, most frames).
  const double reach = offset / params.max_depth_m;
  bool in_range = false;
  for (const double u : {0.0, static_cast<double>(cols * kCellPx - 1)}) {
    for (const double v : {0.0, static_cast<double>(rows * kCellPx - 1)}) {
      in_range = in_range || normal.dot(Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0)) >= reach;
    }
  }
  if (!in_range) return false;
  cells_.create(rows, cols, CV_8UC1);
  ray_x_.resize(static_cast<size_t>(cols));
  for (int gx = 0; gx < cols; ++gx) ray_x_[static_cast<size_t>(gx)] = static_cast<float>((gx * kCellPx + kCellPx / 2 - k.cx) / k.fx);
  const double cos_incidence = std::cos(params.max_incidence_deg * M_PI / 180.0);
  const auto cos2 = static_cast<float>(cos_incidence * cos_incidence), margin = static_cast<float>(params.depth_margin_m);
  const auto max_depth = static_cast<float>(params.max_depth_m), plane_offset = static_cast<float>(offset);
  const auto nx = static_cast<float>(normal.x()), flush_fraction = static_cast<float>(kFlushFraction);
  const auto flush_min = static_cast<float>(kFlushMinM);
  int flush_cells = 0;
  code_.resize(static_cast<size_t>(cols));
  for (int gy = 0; gy < rows; ++gy) {
    const auto ray_y = static_cast<float>((gy * kCellPx + kCellPx / 2 - k.cy) / k.fy);
    const RowPlane plane{nx, static_cast<float>(normal.y() * ray_y + normal.z()), ray_y * ray_y + 1.f, plane_offset,
                         max_depth, cos2, margin, flush_min, flush_fraction};
    flush_cells += classify_row(samples.ptr<float>(gy), ray_x_.data(), code_.data(), cells_.ptr<uint8_t>(gy), cols, plane);
  }
  // Nothing lying in the plane: no sill or lintel can close an opening.
  return flush_cells >= 2 * kClosingCells;
}

bool WallOpeningFinder::aim_beam(const Eigen::Vector3d& normal, double offset, const CameraIntrinsics& k,
                                 const WallOpeningParams& params) {
  if (params.sonar_half_angle_deg <= 0) return false;
  // The wall echoes into the sonar only when it faces it within the beam (the nearest point of the
  // plane in the beam is then its foot); a wall seen more obliquely says nothing.
  const double half = params.sonar_half_angle_deg * M_PI / 180.0;
  if (normal.z() < std::cos(half)) return false;
  beam_distance_m_ = offset / normal.z();
  const int rows = cells_.rows, cols = cells_.cols;
  const BeamKey key{k.fx, k.fy, k.cx, k.cy, half, rows, cols};
  if (!(key == beam_key_)) {  // the beam's cells depend on the camera alone: found once
    beam_key_ = key;
    beam_cells_.clear();
    // Every cell whose centre ray lies in the beam: a frame strip or a sill in it would echo at
    // the plane too, so the whole footprint must be seen through, not a few rays of it. A beam
    // wider than the image may hear what the camera does not see: no cells, no verdict.
    const double tan_half = std::tan(half);
    const bool inside_image = k.cx - k.fx * tan_half >= 0 && k.cx + k.fx * tan_half < cols * kCellPx &&
                              k.cy - k.fy * tan_half >= 0 && k.cy + k.fy * tan_half < rows * kCellPx;
    for (int gy = 0; inside_image && gy < rows; ++gy) {
      const double y = (gy * kCellPx + kCellPx / 2 - k.cy) / k.fy;
      for (int gx = 0; gx < cols; ++gx) {
        const double x = (gx * kCellPx + kCellPx / 2 - k.cx) / k.fx;
        if (x * x + y * y <= tan_half * tan_half) beam_cells_.emplace_back(gx, gy);
      }
    }
  }
  return !beam_cells_.empty();
}

bool WallOpeningFinder::sill_below(int x, int from) const {
  for (int y = from; y < cells_.rows; ++y) {
    const uint8_t cell = cells_.at<uint8_t>(y, x);
    if (!is_wall(cell)) return cell != kSeenThrough;
  }
  return true;
}

bool WallOpeningFinder::pane_like(int x, int sill, const std::vector<PaneBand>& panes) const {
  // Heights along the camera's up (-y) of where the rays of the sill's cell and of the image's top
  // edge meet the plane, in this column.
  const double ray_x = (x * kCellPx + kCellPx / 2 - k_.cx) / k_.fx;
  auto height = [&](double v) {
    const Eigen::Vector3d ray(ray_x, (v - k_.cy) / k_.fy, 1.0);
    const double along = normal_.dot(ray);
    return along > 0 ? -ray.y() * offset_ / along : 0.0;
  };
  const double sill_m = height(sill * kCellPx + kCellPx / 2), view_top_m = height(0);
  return std::any_of(panes.begin(), panes.end(), [&](const PaneBand& pane) {
    return std::abs(pane.bottom_m - sill_m) <= kSillMatchM && pane.top_m >= view_top_m;
  });
}

void WallOpeningFinder::label_candidates() {
  // Candidates are the 4-connected components of see-through cells, found by their row runs
  // (union-find over runs that overlap the row above) rather than cell by cell: a fraction of the
  // work, the same components. The root of each is its first run in raster order (unions keep the
  // smaller index), so the candidates come in the order a raster flood would seed them.
  const int rows = cells_.rows, cols = cells_.cols;
  runs_.clear();
  int previous_begin = 0, previous_end = 0;
  for (int y = 0; y < rows; ++y) {
    const uint8_t* row = cells_.ptr<uint8_t>(y);
    const int begin = static_cast<int>(runs_.size());
    for (int x = 0; x < cols;) {
      if (row[x] != kSeenThrough) {
        ++x;
        continue;
      }
      const int first = x;
      while (x < cols && row[x] == kSeenThrough) ++x;
      runs_.push_back({y, first, x - 1, static_cast<int>(runs_.size())});
    }
    const int end = static_cast<int>(runs_.size());
    // Two pointers over this row's runs and the row above's: each overlapping pair joins.
    for (int a = previous_begin, b = begin; a < previous_end && b < end;) {
      if (runs_[a].first <= runs_[b].last && runs_[b].first <= runs_[a].last) unite(a, b);
      if (runs_[a].last < runs_[b].last) ++a;
      else ++b;
    }
    previous_begin = begin;
    previous_end = end;
  }
  // Each run's candidate, numbered in the order of their roots; then what each one measures.
  candidates_.clear();
  for (size_t i = 0; i < runs_.size(); ++i) {
    CellRun& run = runs_[i];
    const int root = find_root(static_cast<int>(i));
    if (root == static_cast<int>(i)) {
      run.candidate = static_cast<int>(candidates_.size());
      candidates_.push_back(Candidate{run.row, run.row, run.first, run.last, 0, 0, 0});
    } else {
      run.candidate = runs_[static_cast<size_t>(root)].candidate;
    }
    Candidate& candidate = candidates_[static_cast<size_t>(run.candidate)];
    candidate.area += run.last - run.first + 1;
    candidate.bottom = run.row;  // runs come row by row
    candidate.left = std::min(candidate.left, run.first);
    candidate.right = std::max(candidate.right, run.last);
    // The rim: every (candidate cell, other cell) pair of 4-neighbours in the image. A run is
    // maximal, so its left and right neighbours are not see-through.
    const uint8_t* row = cells_.ptr<uint8_t>(run.row);
    if (run.first > 0) add_to_rim(row[run.first - 1], candidate.rim_wall, candidate.rim_other);
    if (run.last < cols - 1) add_to_rim(row[run.last + 1], candidate.rim_wall, candidate.rim_other);
    for (const int dy : {-1, 1}) {
      if (run.row + dy < 0 || run.row + dy >= rows) continue;
      const uint8_t* next = cells_.ptr<uint8_t>(run.row + dy);
      for (int x = run.first; x <= run.last; ++x) {
        if (next[x] != kSeenThrough) add_to_rim(next[x], candidate.rim_wall, candidate.rim_other);
      }
    }
  }
  // The runs grouped by candidate, each group in raster order (a counting sort).
  run_order_.assign(runs_.size(), 0);
  group_begin_.assign(candidates_.size() + 1, 0);
  for (const CellRun& run : runs_) ++group_begin_[static_cast<size_t>(run.candidate) + 1];
  for (size_t c = 0; c < candidates_.size(); ++c) group_begin_[c + 1] += group_begin_[c];
  group_fill_.assign(group_begin_.begin(), group_begin_.end() - 1);
  for (size_t i = 0; i < runs_.size(); ++i) {
    run_order_[static_cast<size_t>(group_fill_[static_cast<size_t>(runs_[i].candidate)]++)] = static_cast<int>(i);
  }
}

int WallOpeningFinder::find_root(int i) {
  while (runs_[static_cast<size_t>(i)].parent != i) {
    CellRun& run = runs_[static_cast<size_t>(i)];
    run.parent = runs_[static_cast<size_t>(run.parent)].parent;  // path halving
    i = run.parent;
  }
  return i;
}

void WallOpeningFinder::unite(int a, int b) {
  const int ra = find_root(a), rb = find_root(b);
  if (ra < rb) runs_[static_cast<size_t>(rb)].parent = ra;
  else if (rb < ra) runs_[static_cast<size_t>(ra)].parent = rb;
}

bool WallOpeningFinder::beam_inside(int candidate) {
  // The candidate's cells stamped in a grid that is never cleared (each call stamps anew), then
  // every beam cell looked up there: one pass over the candidate, none over the grid.
  if (beam_marks_.size() != cells_.size() || beam_stamp_ == std::numeric_limits<int>::max()) {
    beam_marks_.create(cells_.rows, cells_.cols, CV_32SC1);
    set_zero(beam_marks_);
    beam_stamp_ = 0;
  }
  const int stamp = ++beam_stamp_;
  for (int g = group_begin_[static_cast<size_t>(candidate)]; g < group_begin_[static_cast<size_t>(candidate) + 1]; ++g) {
    const CellRun& run = runs_[static_cast<size_t>(run_order_[static_cast<size_t>(g)])];
    std::fill(beam_marks_.ptr<int>(run.row) + run.first, beam_marks_.ptr<int>(run.row) + run.last + 1, stamp);
  }
  for (const cv::Point& cell : beam_cells_) {
    if (beam_marks_.at<int>(cell.y, cell.x) != stamp) return false;
  }
  return true;
}

size_t WallOpeningFinder::find(const cv::Mat& samples, const Eigen::Vector3d& normal, double offset,
                               const CameraIntrinsics& k, const WallOpeningParams& params, const SonarEcho& sonar,
                               const std::vector<PaneBand>& panes) {
  found_ = 0;
  normal_ = normal;
  offset_ = offset;
  k_ = k;
  heard_through_ = 0;
  if (offset <= 0 || !classify(samples, normal, offset, k, params)) return 0;
  const int rows = cells_.rows, cols = cells_.cols;
  const bool beam_on_wall = sonar.heard && aim_beam(normal, offset, k, params);
  label_candidates();
  // Each column's extent of the candidate being judged (stamped with its number + 1).
  column_spans_.assign(static_cast<size_t>(cols), Span{});
  const int min_cells = std::max(1, params.min_area_px / (kCellPx * kCellPx));
  for (size_t c = 0; c < candidates_.size(); ++c) {
    const Candidate& candidate = candidates_[c];
    if (candidate.area < min_cells || !enclosed(candidate.rim_wall, candidate.rim_other, params.rim_fraction)) continue;
    const int label = static_cast<int>(c) + 1;
    const int group_begin = group_begin_[c], group_end = group_begin_[c + 1];
    for (int g = group_begin; g < group_end; ++g) {
      const CellRun& run = runs_[static_cast<size_t>(run_order_[static_cast<size_t>(g)])];
      for (int x = run.first; x <= run.last; ++x) column_spans_[static_cast<size_t>(x)].add(label, run.row);
    }
    // A window: in each of its columns a surface lying in the plane closes it below and above.
    // Not a doorway (the floor under it crosses the plane), not the open space around a
    // free-standing frame (the image border or nothing closes it).
    int columns = 0, closed = 0;
    for (int x = candidate.left; x <= candidate.right; ++x) {
      const Span& span = column_spans_[static_cast<size_t>(x)];
      if (span.label != label) continue;
      const int first = span.first, last = span.last;
      ++columns;
      auto flush_run = [&](int from, int step) {
        for (int i = 0; i < kClosingCells; ++i) {
          const int y = from + i * step;
          if (y < 0 || y >= rows || cells_.at<uint8_t>(y, x) != kFlush) return false;
        }
        return true;
      };
      // A sill or a frame below and a lintel or a frame above close the column. Close to a tall
      // window its lintel lies above the image. Then the wall below must be a sill (wall down to
      // where the plane's returns end, not a frame's bar over another opening: the open space
      // above a free-standing frame), and a confirmed pane of the wall must have its sill at
      // that height and reach above the view (windows in a wall share their sills): the open
      // space above a parapet or a half partition has a "sill" too. A doorway has none (its
      // floor crosses the plane). Not the other way round: a lintel over an opening that runs
      // out of the image's bottom is a doorway as often as a window.
      const bool below = flush_run(last + 1, 1);
      closed += below && (first > 0 ? flush_run(first - 1, -1) : sill_below(x, last + 1) && pane_like(x, last + 1, panes));
    }
    if (closed < params.rim_fraction * columns) continue;
    // The sonar, where its whole beam lies in the opening, hears glass at the plane or the hole's
    // far side beyond it (an open window): then it is no glass, however the wall encloses it.
    if (beam_on_wall && echo_beyond(sonar.range_m, beam_distance_m_, params.depth_margin_m) &&
        beam_inside(static_cast<int>(c))) {
      ++heard_through_;
      continue;
    }
    if (found_ == openings_.size()) openings_.emplace_back();  // kept: no allocation per frame
    WallOpening& opening = openings_[found_++];
    opening.area_cells = candidate.area;
    opening.rim_wall = candidate.rim_wall;
    opening.rim_other = candidate.rim_other;
    opening.runs.clear();
    // Each grid row's outer span: the group's runs come row by row, left to right.
    for (int g = group_begin; g < group_end; ++g) {
      const CellRun& run = runs_[static_cast<size_t>(run_order_[static_cast<size_t>(g)])];
      if (!opening.runs.empty() && opening.runs.back().row == run.row) opening.runs.back().last = run.last;
      else opening.runs.push_back({run.row, run.first, run.last});
    }
  }
  return found_;
}

}  // namespace glassfuse
