#pragma once
// A ROS recording (ROS 1 .bag, ROS 2 .db3 or .mcap) -> a glassfuse dataset folder (docs/dataset.md),
// written into a temporary folder beside the target and renamed into place only when complete.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "glassfuse/depth_image.hpp"

namespace glassfuse::ros {

enum class StampSource { header, bag };

struct ImportOptions {
  std::string bag;                 // a file, or a rosbag2 folder of one storage file
  std::string out;                 // the dataset folder to create; must not exist
  // sensor_msgs/Image (16UC1, mono16, 32FC1) or CompressedImage (compressedDepth); optional when
  // range_topic is given: then a sonar-only dataset (no camera, no frames; docs/dataset.md)
  std::string depth_topic;
  std::string range_topic;         // sensor_msgs/Range; optional (a dataset without sonar.csv rows)
  std::string camera_info_topic;   // sensor_msgs/CameraInfo; optional when `intrinsics` is given
  // geometry_msgs/PoseStamped (the camera's pose as given) or nav_msgs/Odometry (the pose of its
  // child_frame_id in its header.frame_id, a link of the transform tree below); optional
  std::string pose_topic;
  // Poses from tf (docs/ros.md, "Poses"): the pose of `pose_frame` (the camera's optical frame) in
  // `world_frame` ("" = the root of pose_frame's tree), composed through every link of tf_topic,
  // tf_static_topic and an Odometry pose_topic. Either one given reads the two tf topics.
  std::string pose_frame, world_frame;
  std::string tf_topic = "/tf", tf_static_topic = "/tf_static";  // tf2_msgs/TFMessage; either may be absent
  // A dynamic link's end sample is used up to this far before its first / after its last stamp.
  double tf_tolerance_s = 0.1;
  // sensor_msgs/Image mono16 / 16UC1, the ToF's amplitude (IR intensity); optional, written to the
  // dataset's amplitude column, each paired with the depth image of the same header stamp.
  std::string amplitude_topic;
  std::optional<CameraIntrinsics> intrinsics;  // overrides CameraInfo
  StampSource stamps = StampSource::header;
  // A time window, in seconds of receive time after the bag's first message: messages before
  // `start_s` or after `end_s` are skipped (and counted). Unset: the whole bag.
  std::optional<double> start_s, end_s;
  // Depth frames held in memory while no CameraInfo (or Range) has arrived yet; past this the
  // import fails rather than grow without bound.
  size_t max_frames_before_metadata = 100;
  // ... and at most this many bytes of them (40 VGA frames): 100 frames of the largest image are
  // 3.2 GB, from a file of 220 kB (zstd); with this, import's peak stays under 300 MB.
  size_t max_bytes_before_metadata = size_t{24} << 20;
  std::function<void(double)> progress;  // 0..1, called now and then
};

struct TopicCount {
  std::string topic, type;
  uint64_t messages = 0;
};

struct ImportSummary {
  std::string format;               // "ROS 1 bag", "rosbag2 sqlite3", "MCAP"
  bool sonar_only = false;          // no --depth: no camera, no frames
  int width = 0, height = 0;
  std::string depth_encoding;
  CameraIntrinsics intrinsics;
  bool intrinsics_from_camera_info = false;
  uint64_t frames = 0, sonar = 0, poses = 0, camera_infos = 0;
  // Poses: from tf / Odometry, the chain used ("odom -> base_link -> camera"), the transforms read,
  // those refused (not finite, not a unit quaternion, no frame, stamp 0), and the stamps at which
  // some link had no value (no pose written there). PoseStamped poses refused as not finite / not unit.
  std::string pose_chain;
  uint64_t transforms = 0, transforms_refused = 0, poses_unresolved = 0, poses_refused = 0;
  // Range messages whose min_range/max_range/field_of_view differ from the first one's (the first's
  // are the dataset's sonar limits).
  uint64_t sonar_limits_differ = 0;
  // --amplitude: frames written with their amplitude; amplitude images no depth image of their
  // header stamp took (within the next kAmplitudeLookahead depth frames), not written.
  uint64_t frames_with_amplitude = 0, amplitude_unmatched = 0;
  uint64_t sonar_no_echo = 0;       // +inf ranges, written as max_range (the dataset's "no echo")
  uint64_t sonar_skipped = 0;       // NaN or -inf ranges, not written
  uint64_t invalid_depth_pixels = 0, out_of_range_depth_pixels = 0;  // 32FC1 pixels written as 0
  uint64_t outside_window = 0;      // messages before --start or after --end, not read
  std::vector<TopicCount> ignored;  // topics in the bag that were not asked for
  int64_t first_stamp_ns = 0, last_stamp_ns = 0;
};

// How many depth frames a frame waits for its amplitude (and an amplitude for its frame): a driver
// publishes the pair from one capture, so in a bag they lie within a message or two of each other.
inline constexpr size_t kAmplitudeLookahead = 8;

// Throws BagError (a bad file, topic or message: the text names the topic and message index) or
// io::DatasetError (the output). On any error nothing is left at `out`.
ImportSummary import_bag(const ImportOptions& options);

std::string describe(const ImportSummary& summary);  // a few lines for the terminal

}  // namespace glassfuse::ros
