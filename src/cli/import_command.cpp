// `glassfuse import BAG --out DATASET [--depth TOPIC] [--range TOPIC] [--camera-info TOPIC] [--pose TOPIC]
// [--pose-frame F [--world-frame W]] [--amplitude TOPIC]`
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "glassfuse/ros/bag_import.hpp"
#include "progress.hpp"

namespace glassfuse::cli {

namespace {

CameraIntrinsics parse_intrinsics(const std::string& text) {
  std::vector<double> v;
  std::istringstream in(text);
  std::string field;
  while (std::getline(in, field, ',')) {
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(field, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != field.size() || !std::isfinite(x)) throw CLI::ValidationError("--intrinsics", "'" + field + "' is not a number");
    v.push_back(x);
  }
  if (v.size() != 4 || v[0] <= 0 || v[1] <= 0) throw CLI::ValidationError("--intrinsics", "expected fx,fy,cx,cy with fx, fy > 0");
  return {v[0], v[1], v[2], v[3]};
}

}  // namespace

void add_import_command(CLI::App& app) {
  struct Options {
    ros::ImportOptions import;
    std::string intrinsics, stamps = "header";
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("import", "Turn a ROS recording (ROS 1 .bag, ROS 2 .db3 or .mcap) into a dataset folder");
  cmd->add_option("bag", o->import.bag, "ROS 1 .bag, rosbag2 .db3 or .mcap file (or a rosbag2 folder of one such file)")->required();
  cmd->add_option("--out", o->import.out, "Dataset folder to create (must not exist; appears only when complete)")->required();
  cmd->add_option("--depth", o->import.depth_topic,
                  "Depth topic: sensor_msgs/Image 16UC1/mono16 (mm) or 32FC1 (m, NaN = none), or CompressedImage "
                  "'16UC1; compressedDepth'. Without it, --range makes a sonar-only dataset (no camera, no frames)");
  cmd->add_option("--range", o->import.range_topic, "Sonar topic: sensor_msgs/Range (without it the dataset has no sonar readings)");
  cmd->add_option("--camera-info", o->import.camera_info_topic, "sensor_msgs/CameraInfo topic (its K gives the intrinsics)");
  cmd->add_option("--pose", o->import.pose_topic,
                  "geometry_msgs/PoseStamped topic (the camera's pose as given) or nav_msgs/Odometry topic (the pose of "
                  "its child_frame_id in its header.frame_id, composed with tf under --pose-frame), written to DATASET/poses.csv");
  cmd->add_option("--pose-frame", o->import.pose_frame,
                  "Poses from tf: the camera's optical frame (x right, y down, z forward), composed from --world-frame "
                  "through every /tf, /tf_static (and Odometry) link as tf2 does");
  cmd->add_option("--world-frame", o->import.world_frame,
                  "The frame poses are in (with --pose-frame; default: the root of --pose-frame's tree, or the Odometry's header.frame_id)");
  cmd->add_option("--tf-topic", o->import.tf_topic, "tf2_msgs/TFMessage topic of the moving links")->capture_default_str();
  cmd->add_option("--tf-static-topic", o->import.tf_static_topic, "tf2_msgs/TFMessage topic of the static links")
      ->capture_default_str();
  cmd->add_option("--tf-tolerance", o->import.tf_tolerance_s,
                  "Seconds a moving link's first/last transform is used before/after it (between two it is interpolated)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--amplitude", o->import.amplitude_topic,
                  "Amplitude / IR topic: sensor_msgs/Image mono16 or 16UC1, paired with the depth by header stamp, "
                  "written to the dataset's amplitude column");
  cmd->add_option("--intrinsics", o->intrinsics, "fx,fy,cx,cy in pixels (instead of, or overriding, --camera-info)");
  cmd->add_option("--stamps", o->stamps, "Frame and sonar stamps from the message headers or the bag's receive time")
      ->check(CLI::IsMember({"header", "bag"}))
      ->capture_default_str();
  cmd->add_option("--start", o->import.start_s, "Skip what was received in the first S seconds of the bag")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--end", o->import.end_s, "Skip what was received more than S seconds after the bag's first message")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] {
    if (o->import.start_s && o->import.end_s && *o->import.end_s <= *o->import.start_s) {
      throw CLI::ValidationError("--end", "must be after --start");
    }
    if (!o->intrinsics.empty()) o->import.intrinsics = parse_intrinsics(o->intrinsics);
    if (o->import.depth_topic.empty()) {
      if (o->import.range_topic.empty()) throw CLI::ValidationError("import", "give --depth TOPIC, or --range TOPIC for a sonar-only dataset");
      if (!o->import.camera_info_topic.empty() || o->import.intrinsics || !o->import.amplitude_topic.empty()) {
        throw CLI::ValidationError("import", "--camera-info, --intrinsics and --amplitude need --depth");
      }
    } else if (o->import.camera_info_topic.empty() && !o->import.intrinsics) {
      throw CLI::ValidationError("import", "give --camera-info TOPIC or --intrinsics fx,fy,cx,cy");
    }
    o->import.stamps = o->stamps == "bag" ? ros::StampSource::bag : ros::StampSource::header;
    ProgressBar bar("import", "");  // read by bytes: a percentage of the bag
    o->import.progress = [&bar](double fraction) { bar.fraction(fraction); };
    const auto start = std::chrono::steady_clock::now();
    const ros::ImportSummary summary = ros::import_bag(o->import);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    bar.finish();
    std::cout << ros::describe(summary) << "wrote " << o->import.out << " in " << seconds << " s\n";
  });
}

}  // namespace glassfuse::cli
