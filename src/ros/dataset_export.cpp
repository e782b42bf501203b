#include "glassfuse/ros/dataset_export.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/dataset_id.hpp"
#include "glassfuse/ros/conversion.hpp"

namespace glassfuse::ros {

namespace fs = std::filesystem;

namespace {

// The names export writes (issue 28): a topic the caller left empty is the bag's when the dataset
// was imported (dataset.yaml `bag:`), else glassfuse's default; each stream's frame_id is the bag's.
struct ExportNames {
  Ros2Topics topics;
  std::string depth_frame, camera_info_frame, amplitude_frame, range_frame;
  uint8_t radiation_type = sensor_msgs::msg::Range_Constants::ULTRASOUND;
};

ExportNames export_names(const Ros2Topics& given, const io::BagOrigin& bag) {
  const Ros2Topics defaults;
  ExportNames n;
  n.topics = given;
  const auto pick = [](std::string& topic, const io::BagStream& stream, const std::string& fallback) {
    if (topic.empty()) topic = stream.present() ? stream.topic : fallback;
  };
  pick(n.topics.depth, bag.depth, defaults.depth);
  pick(n.topics.camera_info, bag.camera_info, defaults.camera_info);
  pick(n.topics.amplitude, bag.amplitude, defaults.amplitude);
  pick(n.topics.range, bag.range, defaults.range);
  const auto frame = [](const io::BagStream& stream, const std::string& fallback) {
    return stream.present() ? stream.frame_id : fallback;
  };
  n.depth_frame = frame(bag.depth, given.frame_id);
  n.camera_info_frame = frame(bag.camera_info, n.depth_frame);  // a driver's CameraInfo shares its image's frame
  n.amplitude_frame = frame(bag.amplitude, n.depth_frame);
  n.range_frame = frame(bag.range, given.sonar_frame_id);
  if (bag.radiation_type) n.radiation_type = *bag.radiation_type;
  return n;
}

}  // namespace

ExportSummary export_dataset_mcap(const std::string& dataset_dir, const std::string& result_dir,
                                  const std::string& mcap_path, McapCompression compression, const Ros2Topics& given_topics,
                                  const std::function<void(size_t, size_t)>& progress, bool force_pair) {
  const io::Dataset dataset = io::Dataset::open(dataset_dir);
  if (!result_dir.empty()) io::check_result_pair(dataset, result_dir, force_pair);
  const io::DatasetInfo& info = dataset.info();
  const ExportNames names = export_names(given_topics, info.bag);
  const Ros2Topics& topics = names.topics;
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
      sensor_msgs::msg::Range message = range_message(dataset.sonar_reading(sonar[r]), info.sonar_field_of_view, names.range_frame);
      message.radiation_type(names.radiation_type);
      mcap.write(range, stamp, stamp, encode_cdr(message));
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
    mcap.write(depth, stamp, stamp, encode_cdr(image_message(raw, frame.stamp_ns, names.depth_frame)));
    const cv::Mat amplitude_image = dataset.load_amplitude(f);
    if (!amplitude_image.empty()) {
      sensor_msgs::msg::Image image = image_message(amplitude_image, frame.stamp_ns, names.amplitude_frame);
      image.encoding("mono16");  // what ToF drivers call their amplitude / IR image
      mcap.write(amplitude, stamp, stamp, encode_cdr(image));
      ++s.amplitude;
    }
    mcap.write(camera_info, stamp, stamp,
               encode_cdr(camera_info_message(info.width, info.height, info.intrinsics, frame.stamp_ns, names.camera_info_frame)));
    const auto result = results.find(frame.index);
    if (result != results.end()) {
      const cv::Mat fused_mm = cv::imread((fs::path(result_dir) / result->second.fused).string(), cv::IMREAD_UNCHANGED);
      const cv::Mat glass = cv::imread((fs::path(result_dir) / result->second.mask).string(), cv::IMREAD_UNCHANGED);
      if (fused_mm.type() != CV_16UC1 || glass.type() != CV_8UC1) {
        throw io::DatasetError(result_dir + ": frame " + std::to_string(frame.index) + " has unreadable fused/mask PNGs");
      }
      mcap.write(fused, stamp, stamp, encode_cdr(image_message(fused_mm, frame.stamp_ns, names.depth_frame)));
      mcap.write(mask, stamp, stamp, encode_cdr(image_message(glass, frame.stamp_ns, names.depth_frame)));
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
