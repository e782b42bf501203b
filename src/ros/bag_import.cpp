#include "glassfuse/ros/bag_import.hpp"

#include <unistd.h>

#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/io/safe_paths.hpp"
#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/ros/transform_tree.hpp"

namespace glassfuse::ros {

namespace fs = std::filesystem;

namespace {

constexpr char kImage[] = "sensor_msgs/msg/Image";
constexpr char kCompressedImage[] = "sensor_msgs/msg/CompressedImage";
constexpr char kCameraInfo[] = "sensor_msgs/msg/CameraInfo";
constexpr char kRange[] = "sensor_msgs/msg/Range";
constexpr char kPoseStamped[] = "geometry_msgs/msg/PoseStamped";
constexpr char kOdometry[] = "nav_msgs/msg/Odometry";
constexpr char kTfMessage[] = "tf2_msgs/msg/TFMessage";
constexpr char kOldTfMessage[] = "tf/msg/tfMessage";  // ROS 1's tf, the same layout

std::string topic_list(const std::vector<TopicInfo>& topics) {
  std::string out;
  for (const auto& t : topics) {
    out += "\n  " + t.name + " (" + t.type + (t.message_count ? ", " + std::to_string(t.message_count) + " messages" : "") + ")";
  }
  return out.empty() ? " (none)" : out;
}

// The requested topic, of one of `types`, or a BagError that lists what the bag has.
const TopicInfo* find_topic(BagReader& bag, const std::string& name, const char* option,
                            std::initializer_list<const char*> types) {
  if (name.empty()) return nullptr;
  for (const auto& t : bag.topics()) {
    if (t.name != name) continue;
    for (const char* type : types) {
      if (t.type == type) return &t;
    }
    std::string want;
    for (const char* type : types) want += (want.empty() ? "" : " or ") + std::string(type);
    throw BagError(bag.path() + ": topic '" + name + "' (" + option + ") is " + t.type + ", expected " + want);
  }
  if (!bag.damage().empty()) {
    throw BagError(bag.damage() + "; the part before it has no topic '" + name + "' (" + option + "), only:" + topic_list(bag.topics()));
  }
  throw BagError(bag.path() + ": topic '" + name + "' (" + option + ") is not in the bag; it has:" + topic_list(bag.topics()));
}

// An optional topic: nullptr when the bag does not have it, a BagError when it has another type.
const TopicInfo* find_optional_topic(BagReader& bag, const std::string& name, const char* option,
                                     std::initializer_list<const char*> types) {
  for (const auto& t : bag.topics()) {
    if (t.name == name) return find_topic(bag, name, option, types);
  }
  return nullptr;
}

// A temporary folder beside the target, renamed onto it on commit() and removed otherwise, so the
// dataset appears complete or not at all.
class StagingDir {
 public:
  // "ds/" names the folder ds (its parent was taken to be "ds": "no such folder for --out").
  explicit StagingDir(const fs::path& given) : target_(given.has_filename() ? given : given.parent_path()) {
    const fs::path& target = target_;
    if (fs::exists(target)) throw io::DatasetError(target.string() + ": already exists; importing never overwrites");
    const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
    if (!fs::is_directory(parent)) throw io::DatasetError(parent.string() + ": no such folder for --out");
    path_ = parent / ("." + target.filename().string() + ".import-" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directory(path_);
  }
  ~StagingDir() {
    if (!committed_) {
      std::error_code ignored;
      fs::remove_all(path_, ignored);
    }
  }
  const fs::path& path() const { return path_; }
  void commit() {
    io::seal_manifest(path_.string());  // what it holds is glassfuse's: --overwrite of others may remove it
    fs::rename(path_, target_);
    committed_ = true;
  }

 private:
  fs::path target_, path_;
  bool committed_ = false;
};

struct PendingFrame {
  int64_t stamp_ns;
  cv::Mat depth_mm;
  cv::Mat amplitude;  // empty: none
};

// A depth frame waiting for the amplitude of its header stamp (--amplitude).
struct UnpairedFrame {
  int64_t header_stamp_ns;
  PendingFrame frame;
};

class Importer {
 public:
  Importer(const ImportOptions& options, BagReader& bag) : o_(options), bag_(bag), staging_(options.out) {}

  ImportSummary run() {
    s_.format = bag_.format();
    info_.bag.file = fs::path(o_.bag).filename().string();
    depth_ = find_topic(bag_, o_.depth_topic, "--depth", {kImage, kCompressedImage});
    range_ = find_topic(bag_, o_.range_topic, "--range", {kRange});
    info_topic_ = find_topic(bag_, o_.camera_info_topic, "--camera-info", {kCameraInfo});
    pose_ = find_topic(bag_, o_.pose_topic, "--pose", {kPoseStamped, kOdometry});
    amplitude_ = find_topic(bag_, o_.amplitude_topic, "--amplitude", {kImage});
    s_.sonar_only = depth_ == nullptr;
    if (s_.sonar_only) {
      if (range_ == nullptr) throw BagError(bag_.path() + ": give --depth TOPIC, or --range TOPIC for a sonar-only dataset");
      if (info_topic_ || amplitude_ || o_.intrinsics) {
        throw BagError(bag_.path() + ": --camera-info, --intrinsics and --amplitude need --depth");
      }
    } else if (o_.intrinsics) {
      s_.intrinsics = *o_.intrinsics;
    } else if (info_topic_ == nullptr) {
      throw BagError(bag_.path() + ": no intrinsics: give --camera-info TOPIC or --intrinsics fx,fy,cx,cy");
    }
    use_tree_ = !o_.pose_frame.empty() || !o_.world_frame.empty() || (pose_ && pose_->type == kOdometry);
    if (pose_ && pose_->type == kPoseStamped && use_tree_) {
      throw BagError(bag_.path() + ": --pose " + pose_->name + " is a PoseStamped, which names no child frame: "
                     "--pose-frame/--world-frame take poses from /tf or an Odometry topic");
    }
    if (!o_.pose_frame.empty() || !o_.world_frame.empty()) {
      tf_ = find_optional_topic(bag_, o_.tf_topic, "--tf-topic", {kTfMessage, kOldTfMessage});
      tf_static_ = find_optional_topic(bag_, o_.tf_static_topic, "--tf-static-topic", {kTfMessage, kOldTfMessage});
      if (tf_ == nullptr && tf_static_ == nullptr && pose_ == nullptr) {
        throw BagError(bag_.path() + ": --pose-frame/--world-frame: the bag has neither " + o_.tf_topic + " nor " +
                       o_.tf_static_topic + "; it has:" + topic_list(bag_.topics()));
      }
      if (pose_ == nullptr && o_.pose_frame.empty()) {
        throw BagError(bag_.path() + ": --world-frame needs --pose-frame (the camera's frame) or an Odometry --pose");
      }
    }

    BagMessage m;
    size_t count = 0;
    while (true) {
      try {
        if (!bag_.next(m)) break;
      } catch (const BagError& e) {
        throw BagError(std::string(e.what()) + where_we_were());
      }
      if (!first_log_ns_) first_log_ns_ = m.log_time_ns;
      // /tf_static is latched, published once at the start: it holds for any window.
      if (m.topic != tf_static_ && outside_window(m.log_time_ns)) {
        ++s_.outside_window;
        continue;
      }
      const TopicInfo* topic = m.topic;
      const uint64_t index = counts_[topic]++;
      last_topic_ = topic;
      try {
        if (topic == depth_) {
          on_depth(m, index);
        } else if (topic == range_) {
          on_range(m);
        } else if (topic == info_topic_) {
          on_camera_info(m);
        } else if (topic == pose_) {
          on_pose(m);
        } else if (topic == amplitude_) {
          on_amplitude(m);
        } else if (topic == tf_ || topic == tf_static_) {
          on_tf(m, topic == tf_static_);
        }
      } catch (const MessageError& e) {
        throw BagError(bag_.path() + ": " + topic->name + " message #" + std::to_string(index) + " (" + topic->type +
                       "): " + e.what());
      }
      if (o_.progress && ++count % 64 == 0) o_.progress(bag_.progress());
    }
    if (o_.progress) o_.progress(1.0);
    finish();
    return s_;
  }

 private:
  std::string where_we_were() const {
    if (last_topic_ == nullptr) return " (before the first message)";
    return " (after " + last_topic_->name + " message #" + std::to_string(counts_.at(last_topic_) - 1) + ")";
  }

  int64_t stamp_of(const std_msgs::msg::Header& header, const BagMessage& m) const {
    if (o_.stamps == StampSource::bag) return m.log_time_ns;
    const int64_t stamp = to_nanoseconds(header.stamp());
    if (stamp == 0) throw MessageError("header stamp is 0 (the publisher does not stamp); use --stamps bag");
    return stamp;
  }

  void on_depth(const BagMessage& m, uint64_t index) {
    cv::Mat mm;
    int64_t stamp = 0, header_stamp = 0;
    if (depth_->type == kImage) {
      sensor_msgs::msg::Image image;
      decode(m.data, m.topic->serialization, image);
      DepthConversionStats stats;
      mm = depth_to_millimetres(image, stats);
      s_.invalid_depth_pixels += stats.invalid_pixels;
      s_.out_of_range_depth_pixels += stats.out_of_range_pixels;
      stamp = stamp_of(image.header(), m);
      header_stamp = to_nanoseconds(image.header().stamp());
      if (s_.depth_encoding.empty()) s_.depth_encoding = image.encoding();
      note_stream(info_.bag.depth, m, image.header());
    } else {
      sensor_msgs::msg::CompressedImage image;
      decode(m.data, m.topic->serialization, image);
      mm = compressed_depth_to_millimetres(image);
      stamp = stamp_of(image.header(), m);
      header_stamp = to_nanoseconds(image.header().stamp());
      if (s_.depth_encoding.empty()) s_.depth_encoding = image.format();
      note_stream(info_.bag.depth, m, image.header());
    }
    if (s_.width == 0) {
      s_.width = mm.cols;
      s_.height = mm.rows;
    } else if (mm.cols != s_.width || mm.rows != s_.height) {
      throw MessageError(std::to_string(mm.cols) + "x" + std::to_string(mm.rows) + " after " + std::to_string(s_.width) +
                         "x" + std::to_string(s_.height) + " frames: a dataset has one image size");
    }
    if (amplitude_ != nullptr) {
      pair_frame(header_stamp, {stamp, mm, cv::Mat()});
    } else {
      take_frame({stamp, mm, cv::Mat()});
    }
    (void)index;
  }

  // Pairing by header stamp (also with --stamps bag: the two images' receive times differ). A
  // frame goes on once its amplitude is here, or when kAmplitudeLookahead newer frames came
  // without it; frames keep their order either way.
  void pair_frame(int64_t header_stamp, PendingFrame frame) {
    const auto found = amplitudes_.find(header_stamp);
    if (found != amplitudes_.end()) {
      frame.amplitude = found->second;
      amplitudes_.erase(found);
    }
    // Amplitudes older than this frame's stamp belong to frames already gone.
    for (auto it = amplitudes_.begin(); it != amplitudes_.end() && it->first < header_stamp;) {
      it = amplitudes_.erase(it);
      ++s_.amplitude_unmatched;
    }
    unpaired_.push_back({header_stamp, std::move(frame)});
    release_paired(false);
  }

  void release_paired(bool all) {
    while (!unpaired_.empty() && (all || !unpaired_.front().frame.amplitude.empty() || unpaired_.size() > kAmplitudeLookahead)) {
      take_frame(std::move(unpaired_.front().frame));
      unpaired_.pop_front();
    }
  }

  void on_amplitude(const BagMessage& m) {
    sensor_msgs::msg::Image image;
    decode(m.data, m.topic->serialization, image);
    cv::Mat amplitude = amplitude_of(image);
    note_stream(info_.bag.amplitude, m, image.header());
    const int64_t header_stamp = to_nanoseconds(image.header().stamp());
    for (UnpairedFrame& u : unpaired_) {
      if (u.header_stamp_ns == header_stamp) {
        check_amplitude_size(amplitude, u.frame.depth_mm);
        u.frame.amplitude = std::move(amplitude);
        release_paired(false);
        return;
      }
    }
    if (!unpaired_.empty() && header_stamp < unpaired_.back().header_stamp_ns) {
      ++s_.amplitude_unmatched;  // older than a frame still here, and none of its stamp: its frame went on
      return;
    }
    amplitudes_[header_stamp] = std::move(amplitude);  // ahead of its depth image
    if (amplitudes_.size() > kAmplitudeLookahead) {
      amplitudes_.erase(amplitudes_.begin());
      ++s_.amplitude_unmatched;
    }
  }

  static void check_amplitude_size(const cv::Mat& amplitude, const cv::Mat& depth) {
    if (amplitude.size() != depth.size()) {
      throw MessageError("amplitude " + std::to_string(amplitude.cols) + "x" + std::to_string(amplitude.rows) +
                         " beside a depth image of " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                         ": an amplitude image has the depth's size");
    }
  }

  void take_frame(PendingFrame frame) {
    if (!frame.amplitude.empty()) check_amplitude_size(frame.amplitude, frame.depth_mm);
    if (!writer_) {
      pending_bytes_ += frame.depth_mm.total() * frame.depth_mm.elemSize() + frame.amplitude.total() * frame.amplitude.elemSize();
      pending_.push_back(std::move(frame));
      if (pending_.size() > o_.max_frames_before_metadata || pending_bytes_ > o_.max_bytes_before_metadata) {
        throw MessageError(std::to_string(pending_.size()) + " depth frames and still no " +
                           (have_intrinsics() ? o_.range_topic + " reading" : o_.camera_info_topic + " message") +
                           " (is the topic published?)" + (have_intrinsics() ? "" : "; pass --intrinsics fx,fy,cx,cy"));
      }
      open_writer_when_ready();
    } else {
      write_frame(frame);
    }
  }

  void on_range(const BagMessage& m) {
    sensor_msgs::msg::Range r;
    decode(m.data, m.topic->serialization, r);
    const int64_t stamp = stamp_of(r.header(), m);
    note_stream(info_.bag.range, m, r.header());
    if (!info_.bag.radiation_type) info_.bag.radiation_type = r.radiation_type();
    if (have_range_limits_ && (r.min_range() != static_cast<float>(info_.sonar_min_range) ||
                               r.max_range() != static_cast<float>(info_.sonar_max_range) ||
                               r.field_of_view() != static_cast<float>(info_.sonar_field_of_view))) {
      ++s_.sonar_limits_differ;  // the first message's limits stay the dataset's (counted, said)
    }
    if (!have_range_limits_) {
      if (!(std::isfinite(r.min_range()) && std::isfinite(r.max_range()) && r.min_range() < r.max_range())) {
        throw MessageError("min_range " + std::to_string(r.min_range()) + " and max_range " + std::to_string(r.max_range()) +
                           " are not a range");
      }
      info_.sonar_min_range = r.min_range();
      info_.sonar_max_range = r.max_range();
      info_.sonar_field_of_view = r.field_of_view();
      have_range_limits_ = true;
    }
    double range = r.range();
    if (std::isinf(range) && range > 0) {
      range = info_.sonar_max_range;  // REP 117: +inf = nothing within range
      ++s_.sonar_no_echo;
    } else if (!std::isfinite(range)) {
      ++s_.sonar_skipped;  // NaN: an invalid reading; -inf: too close to measure
      return;
    }
    sonar_.push_back({stamp, range});
    ++s_.sonar;
    open_writer_when_ready();
  }

  void on_camera_info(const BagMessage& m) {
    ++s_.camera_infos;
    if (have_intrinsics()) {
      if (!info_.bag.camera_info.present()) {
        sensor_msgs::msg::CameraInfo info;
        decode(m.data, m.topic->serialization, info);
        note_stream(info_.bag.camera_info, m, info.header());
      }
      return;
    }
    sensor_msgs::msg::CameraInfo info;
    decode(m.data, m.topic->serialization, info);
    note_stream(info_.bag.camera_info, m, info.header());
    s_.intrinsics = intrinsics_of(info);
    s_.intrinsics_from_camera_info = true;
    camera_info_size_ = {static_cast<int>(info.width()), static_cast<int>(info.height())};
    open_writer_when_ready();
  }

  void on_pose(const BagMessage& m) {
    if (pose_->type == kOdometry) {
      FrameTransform t = decode_odometry(m.data, m.topic->serialization);
      if (!info_.bag.pose.present()) info_.bag.pose = {m.topic->name, t.parent};
      if (odometry_parent_.empty()) {
        odometry_parent_ = t.parent;  // the defaults of --world-frame and --pose-frame
        odometry_child_ = t.child;
      }
      add_transform(t, m, false);
      return;
    }
    geometry_msgs::msg::PoseStamped pose;
    decode(m.data, m.topic->serialization, pose);
    note_stream(info_.bag.pose, m, pose.header());
    const auto& p = pose.pose().position();
    const auto& q = pose.pose().orientation();
    CameraPose c;
    c.stamp_ns = stamp_of(pose.header(), m);
    c.position = {p.x(), p.y(), p.z()};
    c.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
    if (!valid_pose(c)) {
      ++s_.poses_refused;  // process would refuse the whole poses.csv for it
      return;
    }
    c.orientation.normalize();
    poses_.push_back(c);
  }

  void on_tf(const BagMessage& m, bool is_static) {
    for (FrameTransform& t : decode_tf_message(m.data, m.topic->serialization)) add_transform(t, m, is_static);
  }

  // A link of the tree at the stamp the dataset uses (the header's, or with --stamps bag the
  // message's receive time). A dynamic link stamped 0 (an unstamped publisher) is counted, not used.
  void add_transform(FrameTransform& t, const BagMessage& m, bool is_static) {
    ++s_.transforms;
    if (o_.stamps == StampSource::bag) t.stamp_ns = m.log_time_ns;
    if (!is_static && t.stamp_ns == 0) {
      ++s_.transforms_refused;
      return;
    }
    const uint64_t before = tree_.refused();
    try {
      tree_.add(t, is_static);
    } catch (const TransformError& e) {
      throw MessageError(e.what());
    }
    s_.transforms_refused += tree_.refused() - before;
  }

  // The stream's topic and first header.frame_id, kept in dataset.yaml's `bag:` for export.
  static void note_stream(io::BagStream& stream, const BagMessage& m, const std_msgs::msg::Header& header) {
    if (stream.present()) return;
    stream.topic = m.topic->name;
    stream.frame_id = header.frame_id();
  }

  // The poses of the tree's chain, at every stamp a dynamic link of it has (where the chain moves);
  // a chain of static links only holds one pose, written at each frame's (or sonar reading's) stamp.
  void resolve_tree_poses() {
    const std::string frame = o_.pose_frame.empty() ? odometry_child_ : o_.pose_frame;
    const std::string world = o_.world_frame.empty() && o_.pose_frame.empty() ? odometry_parent_ : o_.world_frame;
    std::vector<TransformTree::Link> chain;
    try {
      if (frame.empty()) throw TransformError("no Odometry message, so no child frame to take poses of");
      chain = tree_.chain(world, frame);
    } catch (const TransformError& e) {
      throw BagError(bag_.path() + ": poses: " + e.what());
    }
    const std::string chain_world = chain.empty() ? frame : chain.front().up ? chain.front().child : chain.front().parent;
    s_.pose_chain = chain_world;
    for (const auto& link : chain) s_.pose_chain += " -> " + (link.up ? link.parent : link.child);
    if (chain.empty()) s_.pose_chain += " (the world frame itself)";
    if (!info_.bag.pose.present()) info_.bag.pose = {tf_ ? tf_->name : tf_static_ ? tf_static_->name : o_.pose_topic, chain_world};
    std::vector<int64_t> stamps = tree_.stamps(chain);
    if (stamps.empty()) {
      for (const auto& f : written_stamps_) stamps.push_back(f);
      if (stamps.empty()) {
        for (const auto& r : sonar_) stamps.push_back(r.stamp_ns);
      }
    }
    const auto tolerance = static_cast<int64_t>(o_.tf_tolerance_s * 1e9);
    for (const int64_t stamp : stamps) {
      const std::optional<CameraPose> pose = tree_.pose_at(chain, stamp, tolerance);
      if (pose) {
        poses_.push_back(*pose);
      } else {
        ++s_.poses_unresolved;
      }
    }
    if (poses_.empty()) {
      throw BagError(bag_.path() + ": poses: no stamp at which every link of " + s_.pose_chain + " has a value (" +
                     std::to_string(s_.poses_unresolved) + " tried; --tf-tolerance " + std::to_string(o_.tf_tolerance_s) + " s)");
    }
  }

  bool outside_window(int64_t log_ns) const {
    const double t = static_cast<double>(log_ns - *first_log_ns_) * 1e-9;
    return (o_.start_s && t < *o_.start_s) || (o_.end_s && t > *o_.end_s);
  }

  bool have_intrinsics() const { return o_.intrinsics.has_value() || s_.intrinsics_from_camera_info; }

  // The dataset's yaml needs the image size, intrinsics and sonar limits: frames wait for all three.
  void open_writer_when_ready() {
    if (writer_ || (range_ != nullptr && !have_range_limits_)) return;
    if (!s_.sonar_only && (s_.width == 0 || !have_intrinsics())) return;
    if (camera_info_size_.first > 0 && (camera_info_size_.first != s_.width || camera_info_size_.second != s_.height)) {
      throw MessageError("CameraInfo is " + std::to_string(camera_info_size_.first) + "x" +
                         std::to_string(camera_info_size_.second) + ", the depth images " + std::to_string(s_.width) + "x" +
                         std::to_string(s_.height));
    }
    info_.width = s_.width;
    info_.height = s_.height;
    info_.intrinsics = s_.intrinsics;
    info_.depth_scale = 0.001;
    info_.sonar_limits_known = range_ != nullptr;  // no Range, no limits: none are made up
    writer_ = std::make_unique<io::DatasetWriter>(staging_.path().string(), info_);
    for (auto& f : pending_) write_frame(f);
    pending_.clear();
  }

  void write_frame(const PendingFrame& frame) {
    const int64_t stamp = frame.stamp_ns;
    writer_->add_frame(static_cast<int>(s_.frames), stamp, frame.depth_mm, cv::Mat(), cv::Mat(), frame.amplitude);
    if (!frame.amplitude.empty()) ++s_.frames_with_amplitude;
    if (s_.frames == 0) s_.first_stamp_ns = stamp;
    written_stamps_.push_back(stamp);
    s_.last_stamp_ns = stamp;
    ++s_.frames;
  }

  void finish() {
    const auto none_on = [&](const TopicInfo* t) {
      return BagError(bag_.path() + ": no message on " + t->name + " (" + t->type + ")");
    };
    if (depth_ && counts_[depth_] == 0) throw none_on(depth_);
    if (range_ && counts_[range_] == 0) throw none_on(range_);
    if (depth_ && !have_intrinsics()) throw none_on(info_topic_);
    if (range_ && !have_range_limits_) throw BagError(bag_.path() + ": no usable reading on " + range_->name);
    release_paired(true);
    s_.amplitude_unmatched += amplitudes_.size();
    open_writer_when_ready();
    for (const auto& r : sonar_) writer_->add_sonar(r.stamp_ns, r.range_m);
    if (s_.sonar_only && !sonar_.empty()) {
      s_.first_stamp_ns = sonar_.front().stamp_ns;
      s_.last_stamp_ns = sonar_.back().stamp_ns;
    }
    if (use_tree_) resolve_tree_poses();
    // poses.csv must not go back in time; a bag's poses come in receive order.
    std::stable_sort(poses_.begin(), poses_.end(), [](const CameraPose& a, const CameraPose& b) { return a.stamp_ns < b.stamp_ns; });
    for (const auto& p : poses_) writer_->add_pose(p);
    s_.poses = poses_.size();
    writer_->set_bag(info_.bag);  // streams noted after the writer opened (a pose topic, the range's type)
    writer_->close();
    for (const auto& t : bag_.topics()) {
      if (&t != depth_ && &t != range_ && &t != info_topic_ && &t != pose_ && &t != amplitude_ && &t != tf_ && &t != tf_static_) {
        const auto it = counts_.find(&t);
        s_.ignored.push_back({t.name, t.type, it == counts_.end() ? 0 : it->second});
      }
    }
    staging_.commit();
  }

  const ImportOptions& o_;
  BagReader& bag_;
  StagingDir staging_;
  ImportSummary s_;
  io::DatasetInfo info_;
  const TopicInfo *depth_ = nullptr, *range_ = nullptr, *info_topic_ = nullptr, *pose_ = nullptr, *amplitude_ = nullptr;
  const TopicInfo *tf_ = nullptr, *tf_static_ = nullptr;
  bool use_tree_ = false;  // poses from the transform tree (tf, Odometry), not PoseStamped as given
  TransformTree tree_;
  std::string odometry_parent_, odometry_child_;
  std::vector<CameraPose> poses_;
  std::vector<int64_t> written_stamps_;
  const TopicInfo* last_topic_ = nullptr;
  std::map<const TopicInfo*, uint64_t> counts_;
  std::pair<int, int> camera_info_size_{0, 0};
  bool have_range_limits_ = false;
  std::optional<int64_t> first_log_ns_;  // the window's origin
  std::deque<PendingFrame> pending_;
  std::deque<UnpairedFrame> unpaired_;        // --amplitude: frames waiting for theirs, in order
  std::map<int64_t, cv::Mat> amplitudes_;     // --amplitude: images ahead of their depth, by header stamp
  size_t pending_bytes_ = 0;
  std::vector<io::SonarRow> sonar_;
  std::unique_ptr<io::DatasetWriter> writer_;
};

}  // namespace

ImportSummary import_bag(const ImportOptions& options) {
  try {
    io::check_not_an_input(options.out, {options.bag});  // a rosbag2 folder must not receive the dataset
  } catch (const io::PathError& e) {
    throw BagError(e.what());
  }
  auto bag = open_bag(options.bag);
  Importer importer(options, *bag);
  return importer.run();
}

std::string describe(const ImportSummary& s) {
  std::ostringstream out;
  out << "read a " << s.format << ": ";
  if (!s.sonar_only) out << s.frames << " depth frames " << s.width << "x" << s.height << " (" << s.depth_encoding << "), ";
  out << s.sonar << " sonar readings";
  if (s.poses) out << ", " << s.poses << " poses";
  out << "\n";
  if (s.sonar_only) out << "sonar-only: no --depth, so no camera and no frames (process/eval/replay/map refuse it)\n";
  if (!s.pose_chain.empty()) {
    out << "poses of " << s.pose_chain << " from " << s.transforms << " transforms (" << s.transforms_refused
        << " refused: not finite, not unit, unstamped), " << s.poses_unresolved << " stamps without every link (no pose)\n";
  }
  if (s.poses_refused) out << "poses: " << s.poses_refused << " not finite or not a unit quaternion, not written\n";
  if (s.sonar_limits_differ) {
    out << "sonar: " << s.sonar_limits_differ << " Range messages with other min_range/max_range/field_of_view than the first's (the first's kept)\n";
  }
  if (s.frames_with_amplitude || s.amplitude_unmatched) {
    out << "amplitude: " << s.frames_with_amplitude << " of " << s.frames << " frames with the amplitude of their stamp, "
        << s.amplitude_unmatched << " amplitude images matched no depth image (not written)\n";
  }
  if (!s.sonar_only) {
    out << "intrinsics fx " << s.intrinsics.fx << " fy " << s.intrinsics.fy << " cx " << s.intrinsics.cx << " cy "
      << s.intrinsics.cy << (s.intrinsics_from_camera_info ? " from CameraInfo" : " from --intrinsics") << " ("
      << s.camera_infos << " CameraInfo messages)\n";
  }
  out << "stamps " << s.first_stamp_ns << " .. " << s.last_stamp_ns << " ns ("
      << (s.last_stamp_ns - s.first_stamp_ns) / 1e9 << " s)\n";
  if (s.sonar_no_echo || s.sonar_skipped) {
    out << "sonar: " << s.sonar_no_echo << " +inf readings written as max_range (no echo), " << s.sonar_skipped
        << " NaN/-inf readings skipped\n";
  }
  if (s.invalid_depth_pixels || s.out_of_range_depth_pixels) {
    out << "depth: " << s.invalid_depth_pixels << " NaN/inf/non-positive and " << s.out_of_range_depth_pixels
        << " beyond-65.535-m pixels written as 0 (no return)\n";
  }
  if (s.outside_window) out << "window: " << s.outside_window << " messages before --start or after --end not read\n";
  for (const auto& t : s.ignored) out << "skipped topic " << t.topic << " (" << t.type << "): " << t.messages << " messages\n";
  return out.str();
}

}  // namespace glassfuse::ros
