#include "glassfuse/ros/glassfuse_messages.hpp"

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

sensor_msgs::msg::Image image(const msg::Header& h, uint32_t width, uint32_t height, const std::string& encoding,
                              uint32_t step, const std::vector<uint8_t>& data) {
  sensor_msgs::msg::Image m;
  m.header(header_of(h));
  m.width(width);
  m.height(height);
  m.encoding(encoding);
  m.is_bigendian(0);
  m.step(step);
  m.data(data);
  return m;
}

}  // namespace

sensor_msgs::msg::Image depth_image_of(const msg::DepthFrame& f) {
  return image(f.header(), f.width(), f.height(), f.encoding(), f.step(), f.data());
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
  return image(f.header(), f.width(), f.height(), f.encoding(), f.step(), f.depth());
}

sensor_msgs::msg::Image glass_mask_image_of(const msg::FusedDepth& f) {
  return image(f.header(), f.width(), f.height(), "mono8", f.width(), f.glass_mask());
}

}  // namespace glassfuse::ros
