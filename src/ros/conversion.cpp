#include "glassfuse/ros/conversion.hpp"

#include <cmath>
#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "glassfuse/image_limits.hpp"

namespace glassfuse::ros {

namespace {

void check_size(const sensor_msgs::msg::Image& image, size_t bytes_per_pixel) {
  const uint64_t w = image.width(), h = image.height(), step = image.step();
  if (const std::string problem = image_size_problem(w, h); !problem.empty()) throw MessageError("image " + problem);
  if (step < w * bytes_per_pixel || image.data().size() != h * step) {
    throw MessageError(std::to_string(w) + "x" + std::to_string(h) + " " + image.encoding() + " with step " +
                       std::to_string(step) + " needs " + std::to_string(h * step) + " bytes, the message has " +
                       std::to_string(image.data().size()));
  }
}

// A 16UC1 / mono16 image as CV_16UC1 in host (little-endian) order.
cv::Mat copy_16bit(const sensor_msgs::msg::Image& image) {
  const int w = static_cast<int>(image.width()), h = static_cast<int>(image.height());
  check_size(image, 2);
  cv::Mat view(h, w, CV_16UC1, const_cast<uint8_t*>(image.data().data()), image.step());
  cv::Mat out = view.clone();
  if (image.is_bigendian()) {
    for (int y = 0; y < h; ++y) {
      auto* row = out.ptr<uint16_t>(y);
      for (int x = 0; x < w; ++x) row[x] = static_cast<uint16_t>((row[x] >> 8) | (row[x] << 8));
    }
  }
  return out;
}

}  // namespace

cv::Mat depth_to_millimetres(const sensor_msgs::msg::Image& image, DepthConversionStats& stats) {
  const std::string& encoding = image.encoding();
  const int w = static_cast<int>(image.width()), h = static_cast<int>(image.height());
  if (encoding == "16UC1" || encoding == "mono16") return copy_16bit(image);
  if (encoding == "32FC1") {
    check_size(image, 4);
    if (image.is_bigendian()) throw MessageError("big-endian 32FC1 depth is not supported");
    cv::Mat mm(h, w, CV_16UC1);
    for (int y = 0; y < h; ++y) {
      const uint8_t* src = image.data().data() + static_cast<size_t>(y) * image.step();
      auto* dst = mm.ptr<uint16_t>(y);
      for (int x = 0; x < w; ++x) {
        float metres;
        std::memcpy(&metres, src + 4 * x, 4);
        if (!std::isfinite(metres) || metres <= 0) {
          dst[x] = 0;
          ++stats.invalid_pixels;
        } else if (metres * 1000.0f > 65535.0f) {
          dst[x] = 0;
          ++stats.out_of_range_pixels;
        } else {
          dst[x] = static_cast<uint16_t>(std::lround(metres * 1000.0f));
        }
      }
    }
    return mm;
  }
  throw MessageError("encoding '" + encoding + "' is not a depth encoding (16UC1, mono16, 32FC1)");
}

cv::Mat amplitude_of(const sensor_msgs::msg::Image& image) {
  if (image.encoding() != "mono16" && image.encoding() != "16UC1") {
    throw MessageError("encoding '" + image.encoding() + "' is not an amplitude encoding (mono16, 16UC1)");
  }
  return copy_16bit(image);
}

cv::Mat compressed_depth_to_millimetres(const sensor_msgs::msg::CompressedImage& image) {
  const std::string& format = image.format();
  const size_t semicolon = format.find(';');
  const std::string encoding = format.substr(0, semicolon);
  const bool is_compressed_depth = format.find("compressedDepth") != std::string::npos;
  if (!is_compressed_depth) throw MessageError("format '" + format + "' is not compressedDepth");
  if (encoding != "16UC1" && encoding != "mono16") {
    throw MessageError("format '" + format + "': only 16UC1 compressedDepth is supported (32FC1 is inverse-depth quantised)");
  }
  if (format.find("rvl") != std::string::npos) throw MessageError("format '" + format + "': RVL is not supported");
  constexpr size_t kConfigHeader = 12;  // int32 format + float depthParam[2]
  if (image.data().size() <= kConfigHeader) throw MessageError("compressedDepth message of " + std::to_string(image.data().size()) + " bytes has no PNG");
  // The PNG's header first: a 30000x30000 PNG of a few kB took 1.8 GB and 13 s to decode.
  PngHeader header;
  if (!parse_png_header(image.data().data() + kConfigHeader, image.data().size() - kConfigHeader, header)) {
    throw MessageError("compressedDepth data after its 12-byte header is not a PNG");
  }
  if (const std::string problem = image_size_problem(header.width, header.height); !problem.empty()) {
    throw MessageError("compressedDepth PNG " + problem);
  }
  if (header.bit_depth != 16 || header.colour_type != 0) throw MessageError("compressedDepth PNG is not 16-bit single-channel");
  const cv::Mat png(1, static_cast<int>(image.data().size() - kConfigHeader), CV_8UC1,
                    const_cast<uint8_t*>(image.data().data() + kConfigHeader));
  cv::Mat depth = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  if (depth.empty()) throw MessageError("compressedDepth PNG does not decode");
  if (depth.type() != CV_16UC1) throw MessageError("compressedDepth PNG is not 16-bit single-channel");
  return depth;
}

CameraIntrinsics intrinsics_of(const sensor_msgs::msg::CameraInfo& info) {
  const auto& k = info.k();
  CameraIntrinsics in{k[0], k[4], k[2], k[5]};
  if (!(std::isfinite(in.fx) && std::isfinite(in.fy) && in.fx > 0 && in.fy > 0 && std::isfinite(in.cx) && std::isfinite(in.cy))) {
    throw MessageError("CameraInfo K has fx " + std::to_string(in.fx) + ", fy " + std::to_string(in.fy) +
                       " (an uncalibrated camera?); pass --intrinsics fx,fy,cx,cy");
  }
  return in;
}

sensor_msgs::msg::Image image_message(const cv::Mat& image, int64_t stamp_ns, const std::string& frame_id) {
  sensor_msgs::msg::Image m;
  m.header().stamp(to_time(stamp_ns));
  m.header().frame_id(frame_id);
  m.height(static_cast<uint32_t>(image.rows));
  m.width(static_cast<uint32_t>(image.cols));
  switch (image.type()) {
    case CV_16UC1: m.encoding("16UC1"); break;
    case CV_32FC1: m.encoding("32FC1"); break;
    case CV_8UC1: m.encoding("mono8"); break;
    default: throw MessageError("image of OpenCV type " + std::to_string(image.type()) + " has no ROS encoding here");
  }
  m.is_bigendian(0);
  const size_t row = image.cols * image.elemSize();
  m.step(static_cast<uint32_t>(row));
  m.data().resize(row * image.rows);
  for (int y = 0; y < image.rows; ++y) std::memcpy(m.data().data() + y * row, image.ptr(y), row);
  return m;
}

sensor_msgs::msg::CameraInfo camera_info_message(int width, int height, const CameraIntrinsics& in, int64_t stamp_ns,
                                                 const std::string& frame_id) {
  sensor_msgs::msg::CameraInfo m;
  m.header().stamp(to_time(stamp_ns));
  m.header().frame_id(frame_id);
  m.width(static_cast<uint32_t>(width));
  m.height(static_cast<uint32_t>(height));
  m.distortion_model("plumb_bob");
  m.d({0, 0, 0, 0, 0});  // the dataset's depth is already undistorted
  m.k({in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1});
  m.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  m.p({in.fx, 0, in.cx, 0, 0, in.fy, in.cy, 0, 0, 0, 1, 0});
  return m;
}

sensor_msgs::msg::Range range_message(const SonarReading& reading, double field_of_view, const std::string& frame_id) {
  sensor_msgs::msg::Range m;
  m.header().stamp(to_time(reading.stamp_ns));
  m.header().frame_id(frame_id);
  m.radiation_type(sensor_msgs::msg::Range_Constants::ULTRASOUND);
  m.field_of_view(static_cast<float>(field_of_view));
  m.min_range(static_cast<float>(reading.min_range_m));
  m.max_range(static_cast<float>(reading.max_range_m));
  m.range(static_cast<float>(reading.range_m));
  return m;
}

}  // namespace glassfuse::ros
