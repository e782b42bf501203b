#include "glassfuse/ros/dataset_export.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/dataset_id.hpp"
#include "glassfuse/io/map_file.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/scene/scene_messages.hpp"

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

scene::SceneNames scene_names(const Ros2Topics& topics) {
  scene::SceneNames names;
  names.detections = topics.detections;
  names.camera_frame = topics.frame_id;
  names.sonar_frame = topics.sonar_frame_id;
  return names;
}

std::vector<scene::ScenePane> scene_panes(const io::MapFile& map) {
  std::vector<scene::ScenePane> out;
  for (const io::MapFilePane& p : map.panes) {
    scene::ScenePane pane;
    pane.id = p.id;
    pane.outline = p.polygon;
    pane.observations = p.observations;
    pane.confirmed = p.confirmed;
    out.push_back(std::move(pane));
  }
  return out;
}

namespace {

// A result folder keeps each frame's images and detection count, not the detections themselves: the
// exported ones are the mask's largest connected regions, as many as frames.csv counts detections
// (box, pixel count, centroid, mean fused depth, and whether the map filled them, from source/), with
// what only the pipeline knew (the plane, track id, hits, circularity, empty ratio) left 0. All regions
// were 30 times too many (glass_hallway: 3803 for 126 detections, 3686 of them of 10 pixels or fewer:
// the fill's stray pixels). docs/ros.md says so.
scene::FrameDetections export_detections(const io::ResultFrame& row, const cv::Mat& fused_mm, const cv::Mat& glass,
                                         const cv::Mat& source, double depth_scale, int64_t stamp_ns) {
  scene::FrameDetections f;
  f.stamp_ns = stamp_ns;
  f.seq = static_cast<uint64_t>(row.dataset_index());
  f.sonar_range = std::numeric_limits<float>::quiet_NaN();
  f.processing_us = row.processing_us;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(glass > 0, labels, stats, centroids, 8, CV_32S);
  std::vector<int> largest;
  for (int i = 1; i < n; ++i) largest.push_back(i);
  std::stable_sort(largest.begin(), largest.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  largest.resize(std::min(largest.size(), static_cast<size_t>(std::max(0, row.detections))));
  for (const int i : largest) {
    scene::SceneDetection d;
    d.u = static_cast<float>(centroids.at<double>(i, 0));
    d.v = static_cast<float>(centroids.at<double>(i, 1));
    d.x_offset = static_cast<uint32_t>(stats.at<int>(i, cv::CC_STAT_LEFT));
    d.y_offset = static_cast<uint32_t>(stats.at<int>(i, cv::CC_STAT_TOP));
    d.width = static_cast<uint32_t>(stats.at<int>(i, cv::CC_STAT_WIDTH));
    d.height = static_cast<uint32_t>(stats.at<int>(i, cv::CC_STAT_HEIGHT));
    d.filled_pixels = static_cast<uint32_t>(stats.at<int>(i, cv::CC_STAT_AREA));
    const cv::Mat region = labels == i;
    d.depth = static_cast<float>(cv::mean(fused_mm, region)[0] * depth_scale);
    if (!source.empty()) d.source = cv::mean(source, region)[0] > 1.5 ? 1 : 0;  // 1 speckle, 2 map
    f.detections.push_back(d);
  }
  return f;
}

void export_scene(McapWriter& mcap, const scene::SceneMessage& m) {
  const auto t = static_cast<uint64_t>(m.stamp_ns);
  mcap.write(m.topic, m.schema_name, t, t, m.cdr);
}

}  // namespace

ExportSummary export_dataset_mcap(const std::string& dataset_dir, const std::string& result_dir,
                                  const std::string& mcap_path, McapCompression compression, const Ros2Topics& given_topics,
                                  const std::function<void(size_t, size_t)>& progress, bool force_pair,
                                  const ExportOccupancy* occupancy) {
  const io::Dataset dataset = io::Dataset::open(dataset_dir);
  if (!result_dir.empty()) io::check_result_pair(dataset, result_dir, force_pair);
  const io::DatasetInfo& info = dataset.info();
  const ExportNames bag_names = export_names(given_topics, info.bag);
  const Ros2Topics& topics = bag_names.topics;
  std::map<int, io::ResultFrame> results;
  if (!result_dir.empty()) {
    for (const auto& r : io::read_result(result_dir)) results[r.index] = r;
  }
  std::optional<io::MapFile> map;
  if (!result_dir.empty() && fs::exists(fs::path(result_dir) / "map.yaml")) {
    map = io::read_map_file((fs::path(result_dir) / "map.yaml").string());
  }
  scene::SceneNames names = scene_names(topics);
  names.camera_frame = bag_names.depth_frame;  // the scene's camera is the images' frame, the cone the Range's
  names.sonar_frame = bag_names.range_frame;
  // Every channel is declared with its first message (McapWriter::write(topic, type, ...)): a
  // dataset without sonar, amplitude, poses or a result declares none of their channels.
  McapWriter mcap(mcap_path, compression);

  // Frames, sonar and poses interleaved by stamp, as a recorder would have received them.
  ExportSummary s;
  const auto& frames = dataset.frames();
  const auto& sonar = dataset.sonar();
  const auto& poses = dataset.poses();
  size_t f = 0, r = 0, p = 0;
  while (f < frames.size() || r < sonar.size() || p < poses.size()) {
    const int64_t next_frame = f < frames.size() ? frames[f].stamp_ns : std::numeric_limits<int64_t>::max();
    if (p < poses.size() && poses[p].stamp_ns <= next_frame && (r == sonar.size() || poses[p].stamp_ns <= sonar[r].stamp_ns)) {
      export_scene(mcap, scene::transform_message(poses[p], names));
      ++p;
      ++s.poses;
      continue;
    }
    if (r < sonar.size() && sonar[r].stamp_ns < next_frame) {
      const auto stamp = static_cast<uint64_t>(sonar[r].stamp_ns);
      const SonarReading reading = dataset.sonar_reading(sonar[r]);
      sensor_msgs::msg::Range message = range_message(reading, info.sonar_field_of_view, bag_names.range_frame);
      message.radiation_type(bag_names.radiation_type);
      mcap.write(topics.range, "sensor_msgs/msg/Range", stamp, stamp, encode_cdr(message));
      export_scene(mcap, scene::sonar_cone_message(reading.stamp_ns, reading.range_m, info.sonar_field_of_view,
                                                   reading.max_range_m, names));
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
    mcap.write(topics.depth, "sensor_msgs/msg/Image", stamp, stamp, encode_cdr(image_message(raw, frame.stamp_ns, bag_names.depth_frame)));
    const cv::Mat amplitude_image = dataset.load_amplitude(f);
    if (!amplitude_image.empty()) {
      sensor_msgs::msg::Image image = image_message(amplitude_image, frame.stamp_ns, bag_names.amplitude_frame);
      image.encoding("mono16");  // what ToF drivers call their amplitude / IR image
      mcap.write(topics.amplitude, "sensor_msgs/msg/Image", stamp, stamp, encode_cdr(image));
      ++s.amplitude;
    }
    mcap.write(topics.camera_info, "sensor_msgs/msg/CameraInfo", stamp, stamp,
               encode_cdr(camera_info_message(info.width, info.height, info.intrinsics, frame.stamp_ns, bag_names.camera_info_frame)));
    const auto result = results.find(frame.index);
    if (result != results.end()) {
      const cv::Mat fused_mm = cv::imread((fs::path(result_dir) / result->second.fused).string(), cv::IMREAD_UNCHANGED);
      const cv::Mat glass = cv::imread((fs::path(result_dir) / result->second.mask).string(), cv::IMREAD_UNCHANGED);
      if (fused_mm.type() != CV_16UC1 || glass.type() != CV_8UC1 || fused_mm.size() != glass.size()) {
        throw io::DatasetError(result_dir + ": frame " + std::to_string(frame.index) + " has unreadable fused/mask PNGs");
      }
      cv::Mat source;
      if (!result->second.source.empty()) {
        source = cv::imread((fs::path(result_dir) / result->second.source).string(), cv::IMREAD_UNCHANGED);
        if (source.type() != CV_8UC1 || source.size() != glass.size()) {
          throw io::DatasetError(result_dir + ": frame " + std::to_string(frame.index) + " has an unreadable source PNG");
        }
      }
      mcap.write(topics.fused, "sensor_msgs/msg/Image", stamp, stamp, encode_cdr(image_message(fused_mm, frame.stamp_ns, bag_names.depth_frame)));
      mcap.write(topics.mask, "sensor_msgs/msg/Image", stamp, stamp, encode_cdr(image_message(glass, frame.stamp_ns, bag_names.depth_frame)));
      const scene::FrameDetections detections =
          export_detections(result->second, fused_mm, glass, source, info.depth_scale, frame.stamp_ns);
      export_scene(mcap, scene::detections_message(detections, names));
      s.detections += detections.detections.size();
      ++s.results;
    }
    ++f;
    ++s.frames;
    if (progress) progress(f, frames.size());
  }
  // The result's pane map, once, at its stamp (or the last frame's when it has none).
  if (map) {
    const int64_t stamp = map->stamp_ns != 0 || frames.empty() ? map->stamp_ns : frames.back().stamp_ns;
    export_scene(mcap, scene::pane_map_message(scene_panes(*map), stamp, names));
    s.panes = map->panes.size();
  }
  if (occupancy) {
    const int64_t stamp = frames.empty() ? 0 : frames.back().stamp_ns;
    export_scene(mcap, scene::octomap_message(occupancy->binary_data, occupancy->resolution, stamp, names));
    export_scene(mcap, scene::occupancy_markers_message(occupancy->voxels, occupancy->resolution, stamp, names));
    s.voxels = occupancy->voxels.size();
  }
  mcap.close();
  s.messages = mcap.messages();
  return s;
}

}  // namespace glassfuse::ros
