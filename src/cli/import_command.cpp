// `glassfuse import BAG --out DATASET --depth TOPIC --range TOPIC [--camera-info TOPIC] [--pose TOPIC] [--amplitude TOPIC]`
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
                  "Depth topic: sensor_msgs/Image 16UC1/mono16 (mm) or 32FC1 (m, NaN = none), or CompressedImage '16UC1; compressedDepth'")
      ->required();
  cmd->add_option("--range", o->import.range_topic, "Sonar topic: sensor_msgs/Range (without it the dataset has no sonar readings)");
  cmd->add_option("--camera-info", o->import.camera_info_topic, "sensor_msgs/CameraInfo topic (its K gives the intrinsics)");
  cmd->add_option("--pose", o->import.pose_topic, "geometry_msgs/PoseStamped topic, written to DATASET/poses.csv");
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
    if (o->import.camera_info_topic.empty() && !o->import.intrinsics) {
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
