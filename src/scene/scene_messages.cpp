#include "glassfuse/scene/scene_messages.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cmath>
#include <cstdio>

#include "glassfuse/ros/ros2_definitions.hpp"

namespace glassfuse::scene {

namespace {

namespace cdr = eprosima::fastcdr;

// Marker.type and .action (visualization_msgs/msg/Marker constants).
constexpr int32_t kCubeList = 6, kTextViewFacing = 9, kTriangleList = 11;
constexpr int32_t kAdd = 0, kDeleteAll = 3;

struct SceneColor {
  float r, g, b, a;
};
// Confirmed panes cyan, tentative ones faint grey, a prior map's violet: glass stays see-through.
constexpr SceneColor kPaneConfirmed{0.2f, 0.8f, 1.0f, 0.35f}, kPaneTentative{0.7f, 0.7f, 0.7f, 0.15f},
    kPanePrior{0.6f, 0.4f, 1.0f, 0.35f}, kLabel{1, 1, 1, 1}, kSonarEcho{1.0f, 0.6f, 0.1f, 0.25f},
    kSonarNone{0.6f, 0.6f, 0.6f, 0.12f}, kVoxel{0.55f, 0.55f, 0.5f, 0.9f}, kVoxelGlass{0.2f, 0.8f, 1.0f, 0.6f};

// One message's CDR, little-endian with the encapsulation header, on a growing buffer.
class SceneCdr {
 public:
  SceneCdr() : cdr_(buffer_, cdr::Cdr::LITTLE_ENDIANNESS, cdr::Cdr::DDS_CDR) { cdr_.serialize_encapsulation(); }

  template <class T>
  SceneCdr& put(T value) {
    cdr_ << value;
    return *this;
  }
  SceneCdr& put(const std::string& s) {
    cdr_.serialize(s);
    return *this;
  }
  SceneCdr& put(const char* s) { return put(std::string(s)); }
  void length(size_t n) { cdr_ << static_cast<uint32_t>(n); }
  void bytes(const void* data, size_t n) {
    length(n);
    if (n > 0) cdr_.serializeArray(static_cast<const char*>(data), n);
  }
  void time(int64_t stamp_ns) {
    int64_t sec = stamp_ns / 1000000000LL, nsec = stamp_ns % 1000000000LL;
    if (nsec < 0) {
      nsec += 1000000000LL;
      --sec;
    }
    put(static_cast<int32_t>(sec)).put(static_cast<uint32_t>(nsec));
  }
  void header(int64_t stamp_ns, const std::string& frame_id) {
    time(stamp_ns);
    put(frame_id);
  }
  void point(const Eigen::Vector3d& p) { put(p.x()).put(p.y()).put(p.z()); }
  void quaternion(const Eigen::Quaterniond& q) { put(q.x()).put(q.y()).put(q.z()).put(q.w()); }
  void color(const SceneColor& c) { put(c.r).put(c.g).put(c.b).put(c.a); }

  std::vector<uint8_t> take() {
    const auto* p = reinterpret_cast<const uint8_t*>(buffer_.getBuffer());
    return std::vector<uint8_t>(p, p + cdr_.getSerializedDataLength());
  }

 private:
  cdr::FastBuffer buffer_;  // grows as written
  cdr::Cdr cdr_;
};

// What one Marker says; the fields it leaves out are written empty (identity pose, no texture, no mesh).
struct SceneMarker {
  std::string ns;
  int32_t id = 0, type = 0, action = kAdd;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  SceneColor color{1, 1, 1, 1};
  const std::vector<Eigen::Vector3d>* points = nullptr;
  const std::vector<SceneColor>* colors = nullptr;
  std::string text;
};

void put_marker(SceneCdr& c, const SceneMarker& m, int64_t stamp_ns, const std::string& frame_id) {
  c.header(stamp_ns, frame_id);
  c.put(m.ns).put(m.id).put(m.type).put(m.action);
  c.point(m.position);
  c.quaternion(m.orientation);
  c.point(m.scale);
  c.color(m.color);
  c.put(int32_t{0}).put(uint32_t{0});  // lifetime 0: until replaced
  c.put(false);                        // frame_locked
  c.length(m.points ? m.points->size() : 0);
  if (m.points) {
    for (const auto& p : *m.points) c.point(p);
  }
  c.length(m.colors ? m.colors->size() : 0);
  if (m.colors) {
    for (const auto& col : *m.colors) c.color(col);
  }
  c.put("");          // texture_resource
  c.header(0, "");    // texture: sensor_msgs/CompressedImage, empty
  c.put("");          //   format
  c.length(0);        //   data
  c.length(0);        // uv_coordinates
  c.put(m.text);
  c.put("");          // mesh_resource
  c.put("");          // mesh_file.filename
  c.length(0);        // mesh_file.data
  c.put(false);       // mesh_use_embedded_materials
}

SceneMessage finish(const std::string& topic, const char* schema, int64_t stamp_ns, SceneCdr& c) {
  SceneMessage m;
  m.topic = topic;
  m.schema_name = schema;
  m.stamp_ns = stamp_ns;
  m.cdr = c.take();
  return m;
}

// The pane's triangles as a fan from its first vertex (the outline is convex), both windings so
// that either side of the glass shows.
std::vector<Eigen::Vector3d> pane_triangles(const std::vector<Eigen::Vector3d>& outline) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 1; i + 1 < outline.size(); ++i) {
    out.insert(out.end(), {outline[0], outline[i], outline[i + 1], outline[0], outline[i + 1], outline[i]});
  }
  return out;
}

}  // namespace

SceneChannel scene_channel(const std::string& topic, const std::string& schema_name) {
  SceneChannel c;
  c.topic = topic;
  c.schema_name = schema_name;
  c.schema_text = ros::ros2msg_definition(schema_name);
  return c;
}

SceneChannel channel_of(const SceneMessage& message) { return scene_channel(message.topic, message.schema_name); }

SceneDetection detection_of(const GlassDetection& d) {
  SceneDetection o;
  o.u = d.pixel.x;
  o.v = d.pixel.y;
  o.depth = d.depth_m;
  for (int i = 0; i < 3; ++i) o.normal[i] = static_cast<float>(d.plane.normal[i]);
  o.plane_offset = static_cast<float>(d.plane.offset);
  o.track_id = d.track_id;
  o.hits = d.hits;
  o.x_offset = static_cast<uint32_t>(std::max(0, d.region.x));
  o.y_offset = static_cast<uint32_t>(std::max(0, d.region.y));
  o.width = static_cast<uint32_t>(std::max(0, d.region.width));
  o.height = static_cast<uint32_t>(std::max(0, d.region.height));
  o.filled_pixels = d.filled_pixels;
  o.circularity = d.circularity;
  o.empty_ratio = d.empty_ratio;
  o.source = static_cast<uint8_t>(d.source);
  return o;
}

const char* pane_source_name(PaneSource source) { return source == PaneSource::kPrior ? "prior map" : "flight"; }

ScenePane pane_of(const MapPane& pane) {
  ScenePane p;
  p.id = pane.id;
  p.outline = pane.outline_world();
  p.observations = pane.observations;
  p.confirmed = pane.confirmed;
  p.source = pane.prior ? PaneSource::kPrior : PaneSource::kFlight;
  return p;
}

SceneMessage detections_message(const FrameDetections& frame, const SceneNames& names) {
  SceneCdr c;
  c.header(frame.stamp_ns, names.camera_frame);
  c.put(static_cast<uint64_t>(frame.seq)).put(frame.sonar_used).put(frame.sonar_range).put(frame.processing_us);
  c.length(frame.detections.size());
  for (const SceneDetection& d : frame.detections) {
    c.put(d.u).put(d.v).put(d.depth).put(d.normal[0]).put(d.normal[1]).put(d.normal[2]).put(d.plane_offset);
    c.put(d.track_id).put(d.hits);
    c.put(d.x_offset).put(d.y_offset).put(d.height).put(d.width).put(false);  // RegionOfInterest's order
    c.put(d.filled_pixels).put(d.circularity).put(d.empty_ratio).put(d.source);
  }
  return finish(names.detections, "glassfuse_msgs/msg/GlassDetections", frame.stamp_ns, c);
}

SceneMessage transform_message(const CameraPose& pose, const SceneNames& names) {
  SceneCdr c;
  c.length(1);
  c.header(pose.stamp_ns, names.world_frame);
  c.put(names.camera_frame);
  c.point(pose.position);                    // the camera centre in the world
  c.quaternion(pose.orientation.normalized());  // camera -> world: the child frame's axes in the parent's
  return finish(names.tf, "tf2_msgs/msg/TFMessage", pose.stamp_ns, c);
}

SceneMessage pane_map_message(const std::vector<ScenePane>& panes, int64_t stamp_ns, const SceneNames& names) {
  SceneCdr c;
  c.length(1 + 2 * panes.size());
  SceneMarker clear;  // everything of an earlier map goes: a dropped pane vanishes
  clear.ns = "panes";
  clear.action = kDeleteAll;
  put_marker(c, clear, stamp_ns, names.world_frame);
  for (const ScenePane& pane : panes) {
    const std::vector<Eigen::Vector3d> triangles = pane_triangles(pane.outline);
    SceneMarker polygon;
    polygon.ns = "panes";
    polygon.id = static_cast<int32_t>(pane.id);
    polygon.type = kTriangleList;
    polygon.color = pane.source == PaneSource::kPrior ? kPanePrior : pane.confirmed ? kPaneConfirmed : kPaneTentative;
    polygon.points = &triangles;
    put_marker(c, polygon, stamp_ns, names.world_frame);

    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& v : pane.outline) centre += v;
    if (!pane.outline.empty()) centre /= static_cast<double>(pane.outline.size());
    SceneMarker label;
    label.ns = "pane_labels";
    label.id = static_cast<int32_t>(pane.id);
    label.type = kTextViewFacing;
    label.position = centre;
    label.scale = Eigen::Vector3d(0.1, 0.1, 0.1);  // text height 10 cm
    label.color = kLabel;
    char text[96];
    std::snprintf(text, sizeof text, "pane %u\n%u obs%s\n%s", pane.id, pane.observations,
                  pane.confirmed ? "" : " (tentative)", pane_source_name(pane.source));
    label.text = text;
    put_marker(c, label, stamp_ns, names.world_frame);
  }
  return finish(names.pane_map, "visualization_msgs/msg/MarkerArray", stamp_ns, c);
}

SceneMessage sonar_cone_message(int64_t stamp_ns, double range_m, double field_of_view, double max_range_m,
                                const SceneNames& names) {
  // No echo (REP 117's +inf, or a reading at the sensor's maximum): the whole beam, grey.
  const bool echo = std::isfinite(range_m) && range_m > 0 && range_m < max_range_m;
  const double length = echo ? range_m : max_range_m;
  const double radius = length * std::tan(0.5 * field_of_view);
  // A fan of triangles from the apex (the sensor) to a 16-sided rim at `length` along z.
  constexpr int kSides = 16;
  std::vector<Eigen::Vector3d> triangles;
  for (int i = 0; i < kSides; ++i) {
    const double a0 = 2 * M_PI * i / kSides, a1 = 2 * M_PI * (i + 1) / kSides;
    triangles.insert(triangles.end(), {Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d(radius * std::cos(a0), radius * std::sin(a0), length),
                                       Eigen::Vector3d(radius * std::cos(a1), radius * std::sin(a1), length)});
  }
  SceneMarker cone;
  cone.ns = "sonar";
  cone.type = kTriangleList;
  cone.color = echo ? kSonarEcho : kSonarNone;
  cone.points = &triangles;
  SceneCdr c;
  put_marker(c, cone, stamp_ns, names.camera_frame);
  return finish(names.sonar_cone, "visualization_msgs/msg/Marker", stamp_ns, c);
}

SceneMessage diagnostics_message(const std::vector<SceneDiagnostic>& statuses, int64_t stamp_ns, const SceneNames& names) {
  SceneCdr c;
  c.header(stamp_ns, "");
  c.length(statuses.size());
  for (const SceneDiagnostic& s : statuses) {
    c.put(static_cast<uint8_t>(s.level)).put(s.name).put(s.message).put(s.hardware_id);
    c.length(s.values.size());
    for (const auto& [key, value] : s.values) c.put(key).put(value);
  }
  return finish(names.diagnostics, "diagnostic_msgs/msg/DiagnosticArray", stamp_ns, c);
}

SceneMessage occupancy_markers_message(const std::vector<SceneVoxel>& voxels, double resolution, int64_t stamp_ns,
                                       const SceneNames& names) {
  std::vector<Eigen::Vector3d> centres;
  std::vector<SceneColor> colors;
  centres.reserve(voxels.size());
  colors.reserve(voxels.size());
  for (const SceneVoxel& v : voxels) {
    centres.push_back(v.centre);
    colors.push_back(v.glass ? kVoxelGlass : kVoxel);
  }
  SceneCdr c;
  c.length(2);
  SceneMarker clear;
  clear.ns = "occupied";
  clear.action = kDeleteAll;
  put_marker(c, clear, stamp_ns, names.world_frame);
  SceneMarker cubes;
  cubes.ns = "occupied";
  cubes.type = kCubeList;
  cubes.scale = Eigen::Vector3d::Constant(resolution);
  cubes.color = kVoxel;
  cubes.points = &centres;
  cubes.colors = &colors;
  put_marker(c, cubes, stamp_ns, names.world_frame);
  return finish(names.occupancy, "visualization_msgs/msg/MarkerArray", stamp_ns, c);
}

SceneMessage octomap_message(const std::string& binary_data, double resolution, int64_t stamp_ns, const SceneNames& names) {
  SceneCdr c;
  c.header(stamp_ns, names.world_frame);
  c.put(true).put("OcTree").put(resolution);
  c.bytes(binary_data.data(), binary_data.size());
  return finish(names.octomap, "octomap_msgs/msg/Octomap", stamp_ns, c);
}

}  // namespace glassfuse::scene
