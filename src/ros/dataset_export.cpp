#include "glassfuse/ros/dataset_export.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/dataset_id.hpp"
#include "glassfuse/ros/conversion.hpp"

namespace glassfuse::ros {

namespace fs = std::filesystem;

ExportSummary export_dataset_mcap(const std::string& dataset_dir, const std::string& result_dir,
                                  const std::string& mcap_path, McapCompression compression, const Ros2Topics& topics,
                                  const std::function<void(size_t, size_t)>& progress, bool force_pair) {
  const io::Dataset dataset = io::Dataset::open(dataset_dir);
  if (!result_dir.empty()) io::check_result_pair(dataset, result_dir, force_pair);
  const io::DatasetInfo& info = dataset.info();
  std::map<int, io::ResultFrame> results;
  if (!result_dir.empty()) {
    for (const auto& r : io::read_result(result_dir)) results[r.index] = r;
  }
  McapWriter mcap(mcap_path, compression);
  const uint16_t depth = mcap.add_ros2_channel(topics.depth, "sensor_msgs/msg/Image");
  const uint16_t camera_info = mcap.add_ros2_channel(topics.camera_info, "sensor_msgs/msg/CameraInfo");
  const uint16_t range = mcap.add_ros2_channel(topics.range, "sensor_msgs/msg/Range");
  // The amplitude (mono16) on its own topic, only when the dataset has one.
  uint16_t amplitude = 0;
  bool has_amplitude = false;
  for (const io::DatasetFrame& frame : dataset.frames()) has_amplitude = has_amplitude || !frame.amplitude.empty();
  if (has_amplitude) amplitude = mcap.add_ros2_channel(topics.amplitude, "sensor_msgs/msg/Image");
  uint16_t fused = 0, mask = 0;
  if (!results.empty()) {
    fused = mcap.add_ros2_channel(topics.fused, "sensor_msgs/msg/Image");
    mask = mcap.add_ros2_channel(topics.mask, "sensor_msgs/msg/Image");
  }

  // Frames and sonar interleaved by stamp, as a recorder would have received them.
  ExportSummary s;
  const auto& frames = dataset.frames();
  const auto& sonar = dataset.sonar();
  size_t f = 0, r = 0;
  while (f < frames.size() || r < sonar.size()) {
    if (r < sonar.size() && (f == frames.size() || sonar[r].stamp_ns < frames[f].stamp_ns)) {
      const auto stamp = static_cast<uint64_t>(sonar[r].stamp_ns);
      mcap.write(range, stamp, stamp,
                 encode_cdr(range_message(dataset.sonar_reading(sonar[r]), info.sonar_field_of_view, topics.sonar_frame_id)));
      ++r;
      ++s.sonar;
      continue;
    }
    const io::DatasetFrame& frame = frames[f];
    const auto stamp = static_cast<uint64_t>(frame.stamp_ns);
    // The PNG as stored (16-bit, units of depth_scale): exported bit for bit when the scale is mm.
    cv::Mat raw = dataset.load_depth(f);
    if (raw.type() == CV_32FC1) {
      cv::Mat mm;
      raw.convertTo(mm, CV_16UC1, 1000.0);
      raw = mm;
    }
    mcap.write(depth, stamp, stamp, encode_cdr(image_message(raw, frame.stamp_ns, topics.frame_id)));
    const cv::Mat amplitude_image = dataset.load_amplitude(f);
    if (!amplitude_image.empty()) {
      sensor_msgs::msg::Image image = image_message(amplitude_image, frame.stamp_ns, topics.frame_id);
      image.encoding("mono16");  // what ToF drivers call their amplitude / IR image
      mcap.write(amplitude, stamp, stamp, encode_cdr(image));
      ++s.amplitude;
    }
    mcap.write(camera_info, stamp, stamp,
               encode_cdr(camera_info_message(info.width, info.height, info.intrinsics, frame.stamp_ns, topics.frame_id)));
    const auto result = results.find(frame.index);
    if (result != results.end()) {
      const cv::Mat fused_mm = cv::imread((fs::path(result_dir) / result->second.fused).string(), cv::IMREAD_UNCHANGED);
      const cv::Mat glass = cv::imread((fs::path(result_dir) / result->second.mask).string(), cv::IMREAD_UNCHANGED);
      if (fused_mm.type() != CV_16UC1 || glass.type() != CV_8UC1) {
        throw io::DatasetError(result_dir + ": frame " + std::to_string(frame.index) + " has unreadable fused/mask PNGs");
      }
      mcap.write(fused, stamp, stamp, encode_cdr(image_message(fused_mm, frame.stamp_ns, topics.frame_id)));
      mcap.write(mask, stamp, stamp, encode_cdr(image_message(glass, frame.stamp_ns, topics.frame_id)));
      ++s.results;
    }
    ++f;
    ++s.frames;
    if (progress) progress(f, frames.size());
  }
  mcap.close();
  s.messages = mcap.messages();
  return s;
}

}  // namespace glassfuse::ros
