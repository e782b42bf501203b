#include "glassfuse/map/map_stage.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "glassfuse/errors.hpp"
#include "glassfuse/mask_row_span.hpp"
#include "glassfuse/pixel_bounds.hpp"
#include "glassfuse/simd_clones.hpp"

namespace glassfuse {

namespace {

constexpr double kNearPlaneM = 0.05;  // polygon parts closer to the camera than this are clipped off
constexpr int kOutlineRows = 24;      // rows sampled per detection for its outline

// A deep copy that reuses `out`'s image buffers, and copies every other field whatever the
// pipeline adds to its result.
void copy_result(const PipelineResult& in, PipelineResult& out) {
  cv::Mat fused = out.fused, mask = out.mask;  // our own buffers (shared handles, no copy)
  out = in;                                    // every field; the images now alias the input's
  out.fused = fused;
  out.mask = mask;
  in.fused.copyTo(out.fused);
  in.mask.copyTo(out.mask);
}

Eigen::Vector3d pixel_ray(double u, double v, const CameraIntrinsics& k) {
  return {(u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0};
}

// DepthTraits<T>::from_metres for metres >= 0 without a branch, so the row loop vectorises; it is
// evaluated for every pixel of a span and kept only where the pixel is filled (metres > 0).
inline float encode_depth(float metres, float) { return metres; }
inline uint16_t encode_depth(float metres, uint16_t) {
  const float mm = std::min(metres * 1000.f + 0.5f, 65535.f);
  return mm >= 65535.f ? uint16_t{0} : static_cast<uint16_t>(static_cast<int>(mm));
}

// `value` where `take` (0/1), else `old`, bit by bit: a store that always happens, which the
// compiler vectorises (it does not turn a conditional store into a vector one).
template <class T>
T select_bits(T old, T value, int take) {
  using Bits = std::conditional_t<sizeof(T) == 2, uint16_t, uint32_t>;
  static_assert(sizeof(T) == sizeof(Bits), "a 16- or 32-bit depth");
  Bits o, v;
  std::memcpy(&o, &old, sizeof o);
  std::memcpy(&v, &value, sizeof v);
  const auto keep = static_cast<Bits>(-take);
  const auto bits = static_cast<Bits>((o & static_cast<Bits>(~keep)) | (v & keep));
  T out;
  std::memcpy(&out, &bits, sizeof out);
  return out;
}

struct RowFill {
  int drawn = 0, blocked = 0, filled = 0;
  int first = 0, last = -1;  // filled pixels lie in [first, last], relative to the span
};

// One row span of a pane: `count` pixels whose inverse depth runs from `w0` by `dw` per pixel; the
// rules of docs/map.md. Two branch-free passes that GCC vectorises (-fopt-info-vec): the first has
// only 32-bit lanes (depth: one float division per pixel; the return's verdict), the second writes
// mask and depth. Fused into one loop the lanes' mixed widths (8, 16, 32 bits) cost as much as the
// scalar loop did. `depth` is scratch of `count` floats: after the call, the depth of each pixel
// filled, 0 elsewhere. Inlined into fill_span, once per instruction set.
template <class T>
inline __attribute__((always_inline)) RowFill fill_row(const float* __restrict metric, uint8_t* __restrict mask,
                                                       T* __restrict fused, float* __restrict depth, int count, float w0,
                                                       int index0, float dw, float max_depth, float margin) {
  RowFill row;
  int drawn = 0, blocked = 0, filled = 0;
  for (int i = 0; i < count; ++i) {
    const float z = 1.f / (w0 + dw * static_cast<float>(index0 + i));
    const float r = metric[i];
    const int in_view = (z > 0.f) & (z <= max_depth);
    const int has_return = r > 0.f;
    const int before = has_return & (r < z - margin);   // something stands before the pane: blocked
    const int at_pane = has_return & (r <= z + margin);  // before it or within the margin: left
    drawn += in_view;
    blocked += in_view & before;
    depth[i] = (in_view & (at_pane ^ 1)) != 0 ? z : 0.f;
  }
  for (int i = 0; i < count; ++i) {
    const float z = depth[i];
    const int fill = (z > 0.f) & (mask[i] == 0);  // glass already in the mask stays
    mask[i] = static_cast<uint8_t>(mask[i] | -fill);
    fused[i] = select_bits(fused[i], encode_depth(z, T{}), fill);
    depth[i] = fill != 0 ? z : 0.f;
    filled += fill;
  }
  row.drawn = drawn;
  row.blocked = blocked;
  row.filled = filled;
  if (filled > 0) {
    while (!(depth[row.first] > 0.f)) ++row.first;
    row.last = count - 1;
    while (!(depth[row.last] > 0.f)) --row.last;
  }
  return row;
}

// The row loop in an AVX2 build too (8 lanes instead of SSE2's 4: half the time in bench_map).
GLASSFUSE_SIMD_CLONES RowFill fill_span(const float* metric, uint8_t* mask, uint16_t* fused, float* depth, int count,
                                       float w0, int index0, float dw, float max_depth, float margin) {
  return fill_row(metric, mask, fused, depth, count, w0, index0, dw, max_depth, margin);
}
GLASSFUSE_SIMD_CLONES RowFill fill_span(const float* metric, uint8_t* mask, float* fused, float* depth, int count,
                                       float w0, int index0, float dw, float max_depth, float margin) {
  return fill_row(metric, mask, fused, depth, count, w0, index0, dw, max_depth, margin);
}

// The fused image's depth in metres at each wall-opening cell's centre:
// outside the mask the frame's return before the sonar filter (0 = none), inside it minus the
// glass's depth.
template <class T>
void wall_samples(const PipelineResult& frame, cv::Mat& out) {
  constexpr int c = WallOpeningFinder::kCellPx;
  out.create(frame.mask.rows / c, frame.mask.cols / c, CV_32FC1);
  for (int gy = 0; gy < out.rows; ++gy) {
    const T* fused = frame.fused.ptr<T>(gy * c + c / 2) + c / 2;
    const uint8_t* mask = frame.mask.ptr<uint8_t>(gy * c + c / 2) + c / 2;
    float* row = out.ptr<float>(gy);
    for (int gx = 0; gx < out.cols; ++gx) {
      const float metres = DepthTraits<T>::to_metres(fused[gx * c]);
      row[gx] = mask[gx * c] != 0 ? -metres : metres;
    }
  }
}

// Pixels from..to of row y: the fused image's depth outside the mask in metres (0 = no return or
// glass), into the same pixels of `out` (CV_32FC1): the returns the opening's fill is judged by.
template <class T>
void unfiltered_span(const PipelineResult& frame, int y, int from, int to, cv::Mat& out) {
  const T* __restrict fused = frame.fused.ptr<T>(y);
  const uint8_t* __restrict mask = frame.mask.ptr<uint8_t>(y);
  float* __restrict metres = out.ptr<float>(y);
  for (int x = from; x <= to; ++x) metres[x] = mask[x] != 0 ? 0.f : DepthTraits<T>::to_metres(fused[x]);
}

}  // namespace

const char* map_frame_status_name(MapFrameStatus status) {
  switch (status) {
    case MapFrameStatus::kDisabled: return "disabled";
    case MapFrameStatus::kNoPose: return "no_pose";
    case MapFrameStatus::kUsed: return "used";
  }
  return "unknown";
}

struct MapStage::View {
  uint32_t id = 0;
  uint32_t observations = 0;
  Eigen::Vector3d normal;  // camera frame
  double offset = 0;
  std::vector<Eigen::Vector2d> polygon;  // pixels
  int y0 = 0, y1 = -1;                   // rows to draw, inclusive
};

MapStage::MapStage(const MapParams& params) { set_parameters(params); }

void MapStage::set_parameters(const MapParams& params) {
  params_ = params;
  params_.reset = false;
  if (params.reset) clear();
  map_.set_parameters(params_);
}

void MapStage::observe(const PipelineResult& result, const CameraIntrinsics& k, const CameraPose& pose,
                       int64_t stamp_ns) {
  sightings_.clear();
  retracted_.clear();
  const Eigen::Matrix3d rotation = pose.orientation.toRotationMatrix();
  for (const GlassDetection& d : result.detections) {
    if (d.source != DetectionSource::kSpeckle || d.region.empty()) continue;
    // The filled region's outline: its first and last glass pixel on evenly spaced rows, laid
    // onto the detection's plane.
    outline_.clear();
    int previous_row = -1;
    for (int i = 0; i <= kOutlineRows; ++i) {
      const int row = d.region.y + (d.region.height - 1) * i / kOutlineRows;
      if (row == previous_row) continue;
      previous_row = row;
      int first = 0, last = 0;
      if (!mask_row_span(result.mask.ptr<uint8_t>(row), d.region.x, d.region.br().x, first, last)) continue;
      for (int x : {first, last}) {
        const Eigen::Vector3d ray = pixel_ray(x, row, k);
        const double denominator = d.plane.normal.dot(ray);
        if (std::abs(denominator) < 1e-6) continue;
        const double depth = d.plane.offset / denominator;
        if (!(depth > 0)) continue;
        outline_.push_back(rotation * (depth * ray) + pose.position);
      }
    }
    PaneObservation o;
    o.normal = rotation * d.plane.normal;
    o.offset = d.plane.offset + o.normal.dot(pose.position);
    o.outline = outline_;
    o.stamp_ns = stamp_ns;
    o.viewpoint = pose.position;
    const uint32_t id = map_.integrate(o);
    if (id != 0) sightings_.emplace_back(static_cast<size_t>(&d - result.detections.data()), id);
    ++stats_.observations;
  }
  // A diffuse thing's sightings (the test's word on the pane they joined, once the whole frame has
  // voted): the pipeline's fill is false glass, as the map's own drawing of it is suspended.
  for (const auto& [index, id] : sightings_) {
    const MapPane* pane = map_.find(id);
    if (pane != nullptr && pane->looks_diffuse()) retracted_.push_back(index);
  }
}

bool MapStage::project(const MapPane& pane, const Eigen::Matrix3d& world_to_camera, const Eigen::Vector3d& position,
                       const CameraIntrinsics& k, cv::Size size, View& view) const {
  view.id = pane.id;
  view.observations = pane.observations;
  view.normal = world_to_camera * pane.normal;
  view.offset = pane.offset - pane.normal.dot(position);
  if (std::abs(view.offset) < 1e-6) return false;  // the camera lies in the pane's plane
  // Polygon into the camera, clipped to z >= near (Sutherland-Hodgman on one plane), projected.
  view.polygon.clear();
  const size_t n = pane.polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a = world_to_camera * (pane.vertex(i) - position);
    const Eigen::Vector3d b = world_to_camera * (pane.vertex((i + 1) % n) - position);
    const bool a_in = a.z() >= kNearPlaneM, b_in = b.z() >= kNearPlaneM;
    auto add = [&](const Eigen::Vector3d& x) {
      view.polygon.emplace_back(k.fx * x.x() / x.z() + k.cx, k.fy * x.y() / x.z() + k.cy);
    };
    if (a_in) add(a);
    if (a_in != b_in) add(a + (kNearPlaneM - a.z()) / (b.z() - a.z()) * (b - a));
  }
  if (view.polygon.size() < 3) return false;
  double lo_x = 1e30, hi_x = -1e30, lo_y = 1e30, hi_y = -1e30;
  for (const auto& p : view.polygon) {
    lo_x = std::min(lo_x, p.x());
    hi_x = std::max(hi_x, p.x());
    lo_y = std::min(lo_y, p.y());
    hi_y = std::max(hi_y, p.y());
  }
  if (hi_x < 0 || lo_x > size.width - 1 || hi_y < 0 || lo_y > size.height - 1) return false;
  view.y0 = std::max(0, static_cast<int>(std::ceil(lo_y)));
  view.y1 = std::min(size.height - 1, static_cast<int>(std::floor(hi_y)));
  return view.y0 <= view.y1;
}

namespace {

// Inside or on a convex polygon of either orientation.
bool inside_convex(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  int sign = 0;
  for (size_t i = 0, previous = polygon.size() - 1; i < polygon.size(); previous = i++) {
    const Eigen::Vector2d edge = polygon[i] - polygon[previous], to_p = p - polygon[previous];
    const double cross = edge.x() * to_p.y() - edge.y() * to_p.x();
    const int s = cross > 0 ? 1 : (cross < 0 ? -1 : 0);
    if (s != 0 && sign != 0 && s != sign) return false;
    if (s != 0) sign = s;
  }
  return true;
}

}  // namespace

// The sonar shares the camera's optical axis (as the sonar filter assumes). Judged only when the
// whole beam (its axis and a ring of 8 rays at the half-angle) lands on the pane's polygon and the
// pane faces the sensor within the half-angle: then every echo of a pane that is there comes from
// the pane itself, at most at its distance along the axis, never from beyond it.
bool MapStage::heard_past(const View& view, const PipelineResult& result, const CameraIntrinsics& k) const {
  if (params_.sonar_half_angle_deg <= 0 || result.sonar != SonarStatus::kUsed) return false;
  const double half = params_.sonar_half_angle_deg * M_PI / 180.0;
  if (std::abs(view.normal.z()) < std::cos(half)) return false;
  const double axis_distance = view.offset / view.normal.z();
  if (!(axis_distance > 0)) return false;
  auto lands = [&](const Eigen::Vector3d& ray) {
    const double along = view.normal.dot(ray);
    if (std::abs(along) < 1e-9 || view.offset / along <= 0) return false;
    return inside_convex(view.polygon, {k.fx * ray.x() / ray.z() + k.cx, k.fy * ray.y() / ray.z() + k.cy});
  };
  if (!lands(Eigen::Vector3d::UnitZ())) return false;
  for (int i = 0; i < 8; ++i) {
    const double phi = i * M_PI / 4;
    if (!lands({std::sin(half) * std::cos(phi), std::sin(half) * std::sin(phi), std::cos(half)})) return false;
  }
  return WallOpeningFinder::echo_beyond(sonar_range_at_frame(result, view.normal), axis_distance,
                                       params_.depth_margin_m);
}

// The reading saw the plane when the camera stood camera_velocity_ * age behind where it is now:
// the plane's offset was then larger by normal . velocity * age, its distance along the axis by
// that over normal.z (rotation in between is not compensated). A reading older than the motion's
// window is left as it is (sonar.max_age_s may be set to seconds).
double MapStage::sonar_range_at_frame(const PipelineResult& result, const Eigen::Vector3d& normal) const {
  if (std::abs(normal.z()) < 0.5 || std::abs(result.sonar_age_s) > CameraMotion::kWindowS) return result.sonar_range_m;
  return result.sonar_range_m - normal.dot(camera_velocity_) * result.sonar_age_s / normal.z();
}

template <class T>
void MapStage::fill(const cv::Mat& metric, const Eigen::Vector3d& normal, double offset, const CameraIntrinsics& k,
                    PipelineResult& out, int y, int origin, int from, int to, Tally& tally) {
  // Depth along the optical axis of pixel (u, v): offset / (normal . ray), ray = ((u-cx)/fx, (v-cy)/fy, 1).
  // Its inverse is linear in u along a row: w = (a u + b) / offset, so a span costs one division.
  // It is stepped from `origin` (<= from), so the pieces of one row span get the depths, to the
  // bit, that the whole span would.
  const double inverse_offset = 1.0 / offset;
  const double a = normal.x() / k.fx;
  const double b = normal.y() * (y - k.cy) / k.fy + normal.z() - a * k.cx;
  const auto w_origin = static_cast<float>((a * origin + b) * inverse_offset);
  const int count = to - from + 1;
  if (row_depth_.size() < static_cast<size_t>(count)) row_depth_.resize(static_cast<size_t>(count));
  const RowFill row = fill_span(metric.ptr<float>(y) + from, out.mask.ptr<uint8_t>(y) + from, out.fused.ptr<T>(y) + from,
                               row_depth_.data(), count, w_origin, from - origin, static_cast<float>(a * inverse_offset),
                               static_cast<float>(params_.max_depth_m), static_cast<float>(params_.depth_margin_m));
  tally.drawn += row.drawn;
  tally.blocked += row.blocked;
  tally.filled += static_cast<uint32_t>(row.filled);
  if (row.filled > 0) tally.bounds.add_span(y, from + row.first, from + row.last);
}

void MapStage::describe(const Eigen::Vector3d& normal, double offset, const CameraIntrinsics& k, const Tally& tally,
                        GlassDetection& detection) {
  detection.filled_pixels = tally.filled;
  if (tally.filled == 0) return;
  detection.source = DetectionSource::kMap;
  detection.region = tally.bounds.rect();
  detection.pixel = tally.bounds.centre();
  // The plane as the speckle fill reports it: in the camera frame, normal towards the camera.
  const double sign = offset < 0 ? 1.0 : -1.0;
  detection.plane.normal = sign * normal;
  detection.plane.offset = sign * offset;
  const double centre_denominator = normal.dot(pixel_ray(detection.pixel.x, detection.pixel.y, k));
  detection.depth_m = std::abs(centre_denominator) > 1e-9 ? static_cast<float>(offset / centre_denominator) : 0.f;
}

template <class T>
void MapStage::draw(const View& view, const CameraIntrinsics& k, PipelineResult& out, int& drawn, int& blocked,
                    GlassDetection& detection) {
  Tally tally;
  const size_t n = view.polygon.size();
  edge_slope_.resize(n);
  for (size_t i = 0, previous = n - 1; i < n; previous = i++) {  // edge (previous, i): dx/dy
    const Eigen::Vector2d& p = view.polygon[i];
    const Eigen::Vector2d& q = view.polygon[previous];
    edge_slope_[i] = p.y() != q.y() ? (q.x() - p.x()) / (q.y() - p.y()) : 0.0;  // a flat edge spans no row
  }
  for (int y = view.y0; y <= view.y1; ++y) {
    // The convex polygon's span on this row.
    double lo = 1e30, hi = -1e30;
    for (size_t i = 0, previous = n - 1; i < n; previous = i++) {
      const Eigen::Vector2d& p = view.polygon[i];
      const Eigen::Vector2d& q = view.polygon[previous];
      if ((p.y() <= y && y < q.y()) || (q.y() <= y && y < p.y())) {
        const double x = p.x() + (y - p.y()) * edge_slope_[i];
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    if (lo > hi) continue;
    const int from = std::max(0, static_cast<int>(std::ceil(lo)));
    const int to = std::min(out.mask.cols - 1, static_cast<int>(std::floor(hi)));
    if (from <= to) fill<T>(*metric_, view.normal, view.offset, k, out, y, from, from, to, tally);
  }
  drawn = tally.drawn;
  blocked = tally.blocked;
  describe(view.normal, view.offset, k, tally, detection);
  detection.track_id = view.id;
  detection.hits = view.observations;
}

template <class T>
void MapStage::fill_opening(const WallOpening& opening, const Eigen::Vector3d& normal, double offset,
                            const CameraIntrinsics& k, PipelineResult& out, GlassDetection& detection) {
  // The opening's cells grown by one cell each way: its edge pixels lie in the wall's cells. Each
  // pixel then passes the fill rule itself, so the wall there stays.
  constexpr int c = WallOpeningFinder::kCellPx;
  Tally tally;
  const int top = opening.runs.front().row, bottom = opening.runs.back().row;
  const int y_end = std::min(out.mask.rows, (bottom + 2) * c);
  for (int y = std::max(0, (top - 1) * c); y < y_end; ++y) {
    int lo = 1 << 30, hi = -1;
    for (const WallOpening::Run& run : opening.runs) {
      if (std::abs(run.row - y / c) > 1) continue;
      lo = std::min(lo, run.first);
      hi = std::max(hi, run.last);
    }
    if (hi < 0) continue;
    const int from = std::max(0, (lo - 1) * c), to = std::min(out.mask.cols - 1, (hi + 2) * c - 1);
    // Only the runs not yet in the mask: glass there stays as it is, and an opening that is a drawn
    // pane already would otherwise cost its whole area each frame for its edge pixels.
    const uint8_t* mask = out.mask.ptr<uint8_t>(y);
    for (int x = from; x <= to;) {
      const uint8_t* run = std::find(mask + x, mask + to + 1, uint8_t{0});
      const int first = static_cast<int>(run - mask);
      if (first > to) break;
      const int last = static_cast<int>(std::find_if(run, mask + to + 1, [](uint8_t m) { return m != 0; }) - mask) - 1;
      unfiltered_span<T>(out, y, first, last, wall_metres_);
      fill<T>(wall_metres_, normal, offset, k, out, y, from, first, last, tally);
      x = last + 1;
    }
  }
  describe(normal, offset, k, tally, detection);
}

void MapStage::fill_openings(const PipelineResult& result, PipelineResult*& target, const CameraIntrinsics& k,
                             const CameraPose& pose, int64_t stamp_ns) {
  const Eigen::Matrix3d rotation = pose.orientation.toRotationMatrix();
  const Eigen::Matrix3d world_to_camera = rotation.transpose();
  // The walls of the confirmed panes in view, each once: panes whose planes agree within the merge
  // gates share one (a window's panes). A wall whose panes are all out of view is not searched:
  // that bounds the cost by what the camera sees, not by the map's size.
  const double cos_gate = std::cos(params_.angle_gate_deg * M_PI / 180.0);
  // A pane's plane in the camera frame, its normal pointing away from the camera (offset >= 0).
  auto camera_plane = [&](const MapPane& pane) {
    const Eigen::Vector3d normal = world_to_camera * pane.normal;
    const double offset = pane.offset - pane.normal.dot(pose.position);
    return offset < 0 ? std::make_pair(Eigen::Vector3d(-normal), -offset) : std::make_pair(normal, offset);
  };
  auto same_wall = [&](const std::pair<Eigen::Vector3d, double>& a, const std::pair<Eigen::Vector3d, double>& b) {
    return a.first.dot(b.first) >= cos_gate && std::abs(a.second - b.second) <= params_.distance_gate_m;
  };
  walls_.clear();
  for (const MapPane& pane : map_.panes()) {
    if (!pane.confirmed || std::find(in_view_.begin(), in_view_.end(), pane.id) == in_view_.end()) continue;
    const auto plane = camera_plane(pane);
    if (plane.second < 1e-6) continue;  // the camera lies in the plane
    if (std::none_of(walls_.begin(), walls_.end(), [&](const auto& wall) { return same_wall(wall, plane); })) {
      walls_.push_back(plane);
    }
  }
  if (walls_.empty()) return;
  // The wall is judged by its returns before the sonar filter: the filter removes whatever lies
  // beyond the sonar's echo (often the wall beside a pane), which would read as an opening. Glass
  // already in the mask is judged by its own depth (wall_openings.hpp). One sample per cell for
  // the search; each span of an opening's fill is converted as it is filled.
  const PipelineResult& frame = target != nullptr ? *target : result;
  const bool millimetres = frame.fused.type() == CV_16UC1;
  if (millimetres) wall_samples<uint16_t>(frame, wall_samples_);
  else wall_samples<float>(frame, wall_samples_);
  WallOpeningParams search;
  search.depth_margin_m = params_.depth_margin_m;
  search.max_depth_m = params_.max_depth_m;
  search.rim_fraction = params_.opening_rim_fraction;
  search.max_incidence_deg = params_.opening_max_incidence_deg;
  search.min_area_px = params_.min_view_pixels;
  search.sonar_half_angle_deg = params_.sonar_half_angle_deg;
  SonarEcho echo;
  echo.heard = result.sonar == SonarStatus::kUsed;
  constexpr int c = WallOpeningFinder::kCellPx;
  for (const auto& wall : walls_) {
    const Eigen::Vector3d& normal = wall.first;
    const double offset = wall.second;
    // The wall's confirmed panes, in view or not, as heights along the camera's up: how high its
    // windows reach where the image's top edge cuts an opening.
    wall_panes_.clear();
    for (const MapPane& pane : map_.panes()) {
      if (!pane.confirmed || pane.polygon.empty() || !same_wall(camera_plane(pane), wall)) continue;
      PaneBand band{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
      for (size_t i = 0; i < pane.polygon.size(); ++i) {
        const double up = -(world_to_camera * (pane.vertex(i) - pose.position)).y();
        band.bottom_m = std::min(band.bottom_m, up);
        band.top_m = std::max(band.top_m, up);
      }
      wall_panes_.push_back(band);
    }
    echo.range_m = sonar_range_at_frame(result, normal);
    const size_t found = opening_finder_.find(wall_samples_, normal, offset, k, search, echo, wall_panes_);
    stats_.openings_heard_through += opening_finder_.heard_through();
    if (found > 0) wall_metres_.create(frame.mask.size(), CV_32FC1);  // each span is converted as it is filled
    for (size_t i = 0; i < found; ++i) {
      const WallOpening& opening = opening_finder_.opening(i);
      ++stats_.openings;
      if (target == nullptr) {
        copy_result(result, out_);
        target = &out_;
      }
      GlassDetection detection;
      if (target->fused.type() == CV_16UC1) fill_opening<uint16_t>(opening, normal, offset, k, *target, detection);
      else fill_opening<float>(opening, normal, offset, k, *target, detection);
      if (detection.filled_pixels == 0) continue;
      stats_.filled_pixels += detection.filled_pixels;
      // Observed only when it added a view's worth of glass (map.min_view_pixels): a pane whose
      // polygon already covers its opening is not observed again by its own drawn pixels every
      // frame; a new pane, or the unseen rest of a known one, is.
      uint32_t id = 0;
      if (detection.filled_pixels >= static_cast<uint32_t>(params_.min_view_pixels)) {
        // Its outline on the plane: each grid row's outer cells' centres (half a cell inside its
        // edge: the polygon does not reach past the opening).
        outline_.clear();
        for (const WallOpening::Run& run : opening.runs) {
          for (const int u : {run.first * c + c / 2, run.last * c + c / 2}) {
            const Eigen::Vector3d ray = pixel_ray(u, run.row * c + c / 2, k);
            const double depth = offset / normal.dot(ray);
            if (depth > 0) outline_.push_back(rotation * (depth * ray) + pose.position);
          }
        }
        PaneObservation observation;
        observation.normal = rotation * normal;
        observation.offset = offset + observation.normal.dot(pose.position);
        observation.outline.swap(outline_);  // lent, not copied: outline_ keeps its buffer
        observation.stamp_ns = stamp_ns;
        observation.speckle = false;
        id = map_.integrate(observation);
        outline_.swap(observation.outline);
      }
      // The fill joins the detection of the drawn pane it was observed into, or else of the drawn
      // pane of this wall whose box it overlaps most: one detection per pane.
      auto joins = target->detections.end();
      int best_overlap = 0;
      for (auto it = target->detections.begin(); it != target->detections.end(); ++it) {
        if (it->source != DetectionSource::kMap) continue;
        if (id != 0 && it->track_id == id) {
          joins = it;
          break;
        }
        const int overlap = (it->region & detection.region).area();
        if (id == 0 && overlap > best_overlap) {
          best_overlap = overlap;
          joins = it;
        }
      }
      if (joins != target->detections.end()) {
        Tally both;
        both.filled = joins->filled_pixels + detection.filled_pixels;
        both.bounds.add(joins->region);
        both.bounds.add(detection.region);
        const Eigen::Vector3d plane_normal = joins->plane.normal;  // the pane's own plane stays
        const double plane_offset = joins->plane.offset;
        describe(plane_normal, plane_offset, k, both, *joins);  // track and hits are the pane's still
        continue;
      }
      detection.track_id = id;
      const MapPane* pane = id != 0 ? map_.find(id) : nullptr;
      detection.hits = pane != nullptr ? pane->observations : 0;
      target->detections.push_back(detection);
    }
  }
}

const PipelineResult& MapStage::apply(const PipelineResult& result, const cv::Mat& filtered_metres,
                                      const CameraIntrinsics& intrinsics, int64_t stamp_ns,
                                      const std::optional<CameraPose>& pose, const cv::Mat& unfiltered_metres) {
  return *run(result, nullptr, filtered_metres, intrinsics, stamp_ns, pose, unfiltered_metres);
}

void MapStage::apply_in_place(PipelineResult& result, const cv::Mat& filtered_metres,
                              const CameraIntrinsics& intrinsics, int64_t stamp_ns,
                              const std::optional<CameraPose>& pose, const cv::Mat& unfiltered_metres) {
  run(result, &result, filtered_metres, intrinsics, stamp_ns, pose, unfiltered_metres);
}

namespace {
template <class T>
void restore_depth(const cv::Mat& raw_metres, int x, int y, cv::Mat& fused) {
  fused.at<T>(y, x) = encode_depth(raw_metres.at<float>(y, x), T());
}
}  // namespace

void MapStage::retract(PipelineResult& target, const cv::Mat& raw_metres) {
  std::vector<GlassDetection>& detections = target.detections;
  // Highest index first, so erasing one leaves the lower ones where they are.
  std::sort(retracted_.rbegin(), retracted_.rend());
  // A pixel a kept detection's region holds may be its glass: it stays.
  kept_regions_.clear();
  for (size_t j = 0; j < detections.size(); ++j) {
    if (std::find(retracted_.begin(), retracted_.end(), j) == retracted_.end()) kept_regions_.push_back(detections[j].region);
  }
  for (size_t i : retracted_) {
    const cv::Rect box = detections[i].region;
    for (int y = box.y; y < box.br().y; ++y) {
      uint8_t* m = target.mask.ptr<uint8_t>(y);
      for (int x = box.x; x < box.br().x; ++x) {
        if (m[x] == 0) continue;
        const cv::Point p(x, y);
        if (std::any_of(kept_regions_.begin(), kept_regions_.end(), [&](const cv::Rect& r) { return r.contains(p); })) continue;
        m[x] = 0;
        if (target.fused.type() == CV_16UC1) restore_depth<uint16_t>(raw_metres, x, y, target.fused);
        else restore_depth<float>(raw_metres, x, y, target.fused);
        ++stats_.retracted_pixels;
      }
    }
  }
  for (size_t i : retracted_) detections.erase(detections.begin() + static_cast<std::ptrdiff_t>(i));
  stats_.detections_retracted = static_cast<int>(retracted_.size());
}

const PipelineResult* MapStage::run(const PipelineResult& result, PipelineResult* target,
                                    const cv::Mat& filtered_metres, const CameraIntrinsics& intrinsics,
                                    int64_t stamp_ns, const std::optional<CameraPose>& pose,
                                    const cv::Mat& unfiltered_metres) {
  const auto start = std::chrono::steady_clock::now();
  stats_ = {};
  if (!params_.enabled) return &result;
  if (!pose) {
    stats_.status = MapFrameStatus::kNoPose;
    return &result;
  }
  if (filtered_metres.type() != CV_32FC1 || filtered_metres.size() != result.mask.size() ||
      result.fused.size() != result.mask.size()) {
    throw InputError(InputErrorCode::kSizeMismatch, "map stage: the metric image does not match the result");
  }
  stats_.status = MapFrameStatus::kUsed;
  metric_ = &filtered_metres;
  camera_velocity_ = motion_.update(*pose, stamp_ns);
  // Reads the speckle detections and their mask: before anything is drawn into `target`.
  observe(result, intrinsics, *pose, stamp_ns);
  if (!retracted_.empty()) {
    const bool raw_fits = unfiltered_metres.type() == CV_32FC1 && unfiltered_metres.size() == result.mask.size();
    if (target == nullptr) {
      copy_result(result, out_);
      target = &out_;
    }
    retract(*target, raw_fits ? unfiltered_metres : filtered_metres);
  }

  const Eigen::Matrix3d world_to_camera = pose->orientation.toRotationMatrix().transpose();
  View view;
  in_view_.clear();
  for (const MapPane& pane : map_.panes()) {
    if (!pane.confirmed || !project(pane, world_to_camera, pose->position, intrinsics, result.mask.size(), view)) continue;
    if (target == nullptr) {  // the copying path: copy once, when the first pane is in view
      copy_result(result, out_);
      target = &out_;
    }
    // A pane with a speckle on it this frame is not judged by the same frame. One the sonar hears
    // past, facing it with its whole beam inside, is not there, at least where the beam is: it is
    // not drawn in this frame either (an open window learnt from its frame, a pane taken out).
    const bool observed = std::any_of(sightings_.begin(), sightings_.end(), [&](const auto& s) { return s.second == pane.id; });
    const bool heard = !observed && heard_past(view, result, intrinsics);
    GlassDetection detection;
    int drawn = 0, blocked = 0;
    if (heard) {
      ++stats_.panes_heard_past;
    } else if (target->fused.type() == CV_16UC1) {
      draw<uint16_t>(view, intrinsics, *target, drawn, blocked, detection);
    } else {
      draw<float>(view, intrinsics, *target, drawn, blocked, detection);
    }
    if (!observed) map_.judge(pane.id, drawn, blocked, heard);
    if (heard) in_view_.push_back(pane.id);  // its wall is still searched: the veto judges the hole
    if (detection.filled_pixels > 0) {
      target->detections.push_back(detection);
      stats_.filled_pixels += detection.filled_pixels;
      ++stats_.panes_drawn;
    }
    if (drawn > 0) in_view_.push_back(pane.id);
  }
  if (params_.fill_openings) fill_openings(result, target, intrinsics, *pose, stamp_ns);
  map_.prune(stamp_ns);
  metric_ = nullptr;
  stats_.elapsed_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return target != nullptr ? target : &result;
}

}  // namespace glassfuse
