#include "glassfuse/dds_tools/scene_conversion.hpp"

#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/occupancy/occupancy_map.hpp"

namespace glassfuse::dds_tools {

scene::FrameDetections scene_detections(const msg::FusedDepth& fused) {
  scene::FrameDetections f;
  f.stamp_ns = msg_conversion::to_nanoseconds(fused.header().stamp());
  f.seq = fused.header().seq();
  f.sonar_used = fused.sonar_used();
  f.sonar_range = fused.sonar_range();
  f.processing_us = fused.processing_us();
  for (const msg::GlassDetection& d : fused.detections()) {
    scene::SceneDetection o;
    o.u = d.u();
    o.v = d.v();
    o.depth = d.depth();
    for (int i = 0; i < 3; ++i) o.normal[i] = d.normal()[i];
    o.plane_offset = d.plane_offset();
    o.track_id = d.track_id();
    o.hits = d.hits();
    o.x_offset = d.region().x_offset();
    o.y_offset = d.region().y_offset();
    o.width = d.region().width();
    o.height = d.region().height();
    o.filled_pixels = d.filled_pixels();
    o.circularity = d.circularity();
    o.empty_ratio = d.empty_ratio();
    o.source = d.source();
    f.detections.push_back(o);
  }
  return f;
}

std::vector<scene::ScenePane> scene_panes(const msg::GlassMap& map) {
  std::vector<scene::ScenePane> out;
  out.reserve(map.panes().size());
  for (const msg::MapPane& p : map.panes()) {
    scene::ScenePane pane;
    pane.id = p.id();
    for (const msg::Point& v : p.polygon()) pane.outline.emplace_back(v.x(), v.y(), v.z());
    pane.observations = p.observations();
    pane.confirmed = p.confirmed();
    out.push_back(std::move(pane));
  }
  return out;
}

std::vector<scene::SceneDiagnostic> scene_diagnostics(const msg::Diagnostics& d) {
  scene::SceneDiagnostic s;
  s.name = d.node();
  s.hardware_id = d.header().frame_id();
  uint64_t lost = d.deadline_misses();
  auto add = [&s](const std::string& key, const std::string& value) { s.values.emplace_back(key, value); };
  add("frames_in", std::to_string(d.frames_in()));
  add("frames_out", std::to_string(d.frames_out()));
  for (const auto& [prefix, counters] : {std::pair{"dropped.", &d.dropped()}, {"rejected.", &d.rejected()},
                                         {"conditions.", &d.conditions()}, {"link.", &d.link()}}) {
    for (const msg::Counter& c : *counters) {
      add(prefix + c.reason(), std::to_string(c.count()));
      if (counters != &d.conditions() && counters != &d.link()) lost += c.count();
    }
  }
  add("deadline_misses", std::to_string(d.deadline_misses()));
  add("sonar_age_s", std::to_string(d.sonar_age()));
  add("processing_p50_ms", std::to_string(d.processing_p50_ms()));
  add("processing_p99_ms", std::to_string(d.processing_p99_ms()));
  s.level = lost > 0 ? scene::DiagnosticLevel::kWarn : scene::DiagnosticLevel::kOk;
  s.message = std::to_string(d.frames_in()) + " frames in, " + std::to_string(d.frames_out()) + " out, " +
              std::to_string(lost) + " dropped, refused or late";
  return {s};
}

std::vector<scene::SceneVoxel> scene_voxels(const std::string& binary_data, double resolution) {
  std::vector<scene::SceneVoxel> out;
  for (const occupancy::OccupiedCell& c : occupancy::occupied_cells_of_binary(binary_data, resolution)) {
    out.push_back({Eigen::Vector3d(c.x, c.y, c.z), c.glass});
  }
  return out;
}

}  // namespace glassfuse::dds_tools
