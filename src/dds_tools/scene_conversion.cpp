#include "glassfuse/dds_tools/scene_conversion.hpp"

#include "glassfuse/components/message_conversion.hpp"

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

}  // namespace glassfuse::dds_tools
