#include "glassfuse/ros/glassfuse_messages.hpp"

#include <algorithm>
#include <string>

#include "glassfuse/ros/conversion.hpp"

namespace glassfuse::ros {

namespace {

std_msgs::msg::Header header_of(const msg::Header& h) {
  std_msgs::msg::Header out;
  out.stamp().sec(h.stamp().sec());
  out.stamp().nanosec(h.stamp().nanosec());
  out.frame_id(h.frame_id());
  return out;
}

// Into `m`, so a writer that keeps its message reuses the pixel buffer frame after frame.
void fill_image(const msg::Header& h, uint32_t width, uint32_t height, const std::string& encoding, uint32_t step,
                const std::vector<uint8_t>& data, sensor_msgs::msg::Image& m) {
  m.header().stamp().sec(h.stamp().sec());
  m.header().stamp().nanosec(h.stamp().nanosec());
  m.header().frame_id(h.frame_id());
  m.width(width);
  m.height(height);
  m.encoding(encoding);
  m.is_bigendian(0);
  m.step(step);
  m.data().assign(data.begin(), data.end());
}

msg::Header header_from(const std_msgs::msg::Header& h, uint64_t seq) {
  msg::Header out;
  out.stamp().sec(h.stamp().sec());
  out.stamp().nanosec(h.stamp().nanosec());
  out.frame_id(h.frame_id());
  out.seq(seq);
  return out;
}

bool same_stamp(const std_msgs::msg::Header& a, const std_msgs::msg::Header& b) {
  return a.stamp().sec() == b.stamp().sec() && a.stamp().nanosec() == b.stamp().nanosec();
}

// glassfuse's and ROS 2's detection and pose types have the same fields under the same names.
template <class From, class To>
void copy_detection(const From& d, To& o) {
  o.u(d.u());
  o.v(d.v());
  o.depth(d.depth());
  o.normal(d.normal());
  o.plane_offset(d.plane_offset());
  o.track_id(d.track_id());
  o.hits(d.hits());
  o.region().x_offset(d.region().x_offset());
  o.region().y_offset(d.region().y_offset());
  o.region().width(d.region().width());
  o.region().height(d.region().height());
  o.filled_pixels(d.filled_pixels());
  o.circularity(d.circularity());
  o.empty_ratio(d.empty_ratio());
  o.source(d.source());
}

template <class From, class To>
void copy_pose(const From& p, To& o) {
  o.position().x(p.position().x());
  o.position().y(p.position().y());
  o.position().z(p.position().z());
  o.orientation().x(p.orientation().x());
  o.orientation().y(p.orientation().y());
  o.orientation().z(p.orientation().z());
  o.orientation().w(p.orientation().w());
}

// Bytes per pixel of the depth encodings the node reads; 0 for any other (the node refuses those
// itself and counts them, so they pass through unchanged).
size_t depth_pixel_bytes(const std::string& encoding) {
  if (encoding == "16UC1" || encoding == "mono16") return 2;
  if (encoding == "32FC1") return 4;
  return 0;
}

}  // namespace

sensor_msgs::msg::Image depth_image_of(const msg::DepthFrame& f) {
  sensor_msgs::msg::Image m;
  fill_depth_image(f, m);
  return m;
}

void fill_depth_image(const msg::DepthFrame& f, sensor_msgs::msg::Image& out) {
  fill_image(f.header(), f.width(), f.height(), f.encoding(), f.step(), f.data(), out);
}

bool fill_amplitude_image(const msg::DepthFrame& f, sensor_msgs::msg::Image& out) {
  if (f.amplitude_encoding().empty() && f.amplitude().empty()) return false;
  fill_image(f.header(), f.width(), f.height(), f.amplitude_encoding(), f.amplitude_step(), f.amplitude(), out);
  return true;
}

sensor_msgs::msg::CameraInfo camera_info_of(const msg::DepthFrame& f) {
  auto info = camera_info_message(static_cast<int>(f.width()), static_cast<int>(f.height()),
                                  CameraIntrinsics{f.fx(), f.fy(), f.cx(), f.cy()}, 0, f.header().frame_id());
  info.header(header_of(f.header()));
  return info;
}

sensor_msgs::msg::Range range_of(const msg::Range& r) {
  sensor_msgs::msg::Range m;
  m.header(header_of(r.header()));
  m.radiation_type(sensor_msgs::msg::Range_Constants::ULTRASOUND);
  m.field_of_view(r.field_of_view());
  m.min_range(r.min_range());
  m.max_range(r.max_range());
  m.range(r.range());
  return m;
}

sensor_msgs::msg::Image fused_depth_image_of(const msg::FusedDepth& f) {
  sensor_msgs::msg::Image m;
  fill_fused_depth_image(f, m);
  return m;
}

sensor_msgs::msg::Image glass_mask_image_of(const msg::FusedDepth& f) {
  sensor_msgs::msg::Image m;
  fill_glass_mask_image(f, m);
  return m;
}

void fill_fused_depth_image(const msg::FusedDepth& f, sensor_msgs::msg::Image& out) {
  fill_image(f.header(), f.width(), f.height(), f.encoding(), f.step(), f.depth(), out);
}

void fill_glass_mask_image(const msg::FusedDepth& f, sensor_msgs::msg::Image& out) {
  fill_image(f.header(), f.width(), f.height(), "mono8", f.width(), f.glass_mask(), out);
}

geometry_msgs::msg::PoseStamped pose_of(const msg::PoseStamped& p) {
  geometry_msgs::msg::PoseStamped m;
  m.header(header_of(p.header()));
  copy_pose(p.pose(), m.pose());
  return m;
}

glassfuse_msgs::msg::GlassDetections detections_of(const msg::FusedDepth& f) {
  glassfuse_msgs::msg::GlassDetections m;
  fill_detections(f, m);
  return m;
}

void fill_detections(const msg::FusedDepth& f, glassfuse_msgs::msg::GlassDetections& m) {
  m.header(header_of(f.header()));
  m.seq(f.header().seq());
  m.sonar_used(f.sonar_used());
  m.sonar_range(f.sonar_range());
  m.processing_us(f.processing_us());
  m.detections().resize(f.detections().size());
  for (size_t i = 0; i < f.detections().size(); ++i) copy_detection(f.detections()[i], m.detections()[i]);
}

void depth_frame_from(const sensor_msgs::msg::Image& image, const sensor_msgs::msg::CameraInfo& info, uint64_t seq,
                      msg::DepthFrame& out) {
  if (info.width() != image.width() || info.height() != image.height()) {
    throw MessageError("CameraInfo is " + std::to_string(info.width()) + "x" + std::to_string(info.height()) +
                       " but the image is " + std::to_string(image.width()) + "x" + std::to_string(image.height()));
  }
  depth_frame_from(image, intrinsics_of(info), seq, out);
}

void depth_frame_from(const sensor_msgs::msg::Image& image, const CameraIntrinsics& k, uint64_t seq,
                      msg::DepthFrame& out) {
  out.header(header_from(image.header(), seq));
  out.width(image.width());
  out.height(image.height());
  out.encoding(image.encoding());
  out.step(image.step());
  out.fx(static_cast<float>(k.fx));
  out.fy(static_cast<float>(k.fy));
  out.cx(static_cast<float>(k.cx));
  out.cy(static_cast<float>(k.cy));
  out.data().assign(image.data().begin(), image.data().end());
  out.amplitude_encoding("");  // `out` is reused: the last frame's amplitude is not this one's
  out.amplitude_step(0);
  out.amplitude().clear();
  const size_t pixel = depth_pixel_bytes(image.encoding());
  if (image.is_bigendian() != 0 && pixel > 1) {
    auto& bytes = out.data();
    for (size_t i = 0; i + pixel <= bytes.size(); i += pixel) std::reverse(bytes.begin() + i, bytes.begin() + i + pixel);
  }
}

void attach_amplitude(const sensor_msgs::msg::Image& image, msg::DepthFrame& out) {
  out.amplitude_encoding(image.encoding());
  out.amplitude_step(image.step());
  out.amplitude().assign(image.data().begin(), image.data().end());
  if (image.is_bigendian() != 0 && depth_pixel_bytes(image.encoding()) == 2) {
    auto& bytes = out.amplitude();
    for (size_t i = 0; i + 2 <= bytes.size(); i += 2) std::swap(bytes[i], bytes[i + 1]);
  }
}

msg::Range range_from(const sensor_msgs::msg::Range& r, uint64_t seq) {
  msg::Range m;
  m.header(header_from(r.header(), seq));
  m.field_of_view(r.field_of_view());
  m.min_range(r.min_range());
  m.max_range(r.max_range());
  m.range(r.range());
  return m;
}

msg::PoseStamped pose_from(const geometry_msgs::msg::PoseStamped& p, uint64_t seq) {
  msg::PoseStamped m;
  m.header(header_from(p.header(), seq));
  copy_pose(p.pose(), m.pose());
  return m;
}

msg::FusedDepth fused_depth_from(const sensor_msgs::msg::Image& depth, const sensor_msgs::msg::Image& mask,
                                 const glassfuse_msgs::msg::GlassDetections& detections) {
  if (!same_stamp(depth.header(), mask.header()) || !same_stamp(depth.header(), detections.header())) {
    throw MessageError("fused depth, mask and detections carry different stamps");
  }
  if (mask.encoding() != "mono8" || mask.width() != depth.width() || mask.height() != depth.height() ||
      mask.data().size() != static_cast<size_t>(mask.width()) * mask.height()) {
    throw MessageError("the glass mask is not a mono8 image of the depth's size");
  }
  msg::FusedDepth f;
  f.header(header_from(depth.header(), detections.seq()));
  f.width(depth.width());
  f.height(depth.height());
  f.encoding(depth.encoding());
  f.step(depth.step());
  f.depth(depth.data());
  f.glass_mask(mask.data());
  f.sonar_used(detections.sonar_used());
  f.sonar_range(detections.sonar_range());
  f.processing_us(detections.processing_us());
  f.detections().reserve(detections.detections().size());
  for (const glassfuse_msgs::msg::GlassDetection& d : detections.detections()) {
    f.detections().emplace_back();
    copy_detection(d, f.detections().back());
  }
  return f;
}

}  // namespace glassfuse::ros
