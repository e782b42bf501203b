#include "glassfuse/io/dataset.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "glassfuse/image_limits.hpp"
#include "glassfuse/io/atomic_file.hpp"
#include "glassfuse/io/echoed.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/io/safe_paths.hpp"
#include "glassfuse/io/yaml_limits.hpp"

namespace glassfuse::io {

namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxCsvBytes = 64u << 20;     // ~1M rows: a 28 h flight at 10 Hz
constexpr size_t kMaxImageBytes = 64u << 20;   // a 640x480 16-bit PNG is < 1 MiB even uncompressed

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  for (auto& f : fields) {
    while (!f.empty() && (f.back() == '\r' || f.back() == ' ')) f.pop_back();
  }
  return fields;
}

// A file of fixed name (frames.csv, sonar.csv, dataset.yaml) of the folder `dir`: a symbolic link
// out of the folder is refused, not followed (its first line was echoed).
std::string fixed_file(const std::string& dir, const char* name) {
  try {
    return confined_path(dir, name);
  } catch (const PathError& e) {
    throw DatasetError((fs::path(dir) / name).string() + ": " + e.what());
  }
}

// A CSV file with a header whose first columns must be `expected`; extra columns are ignored
// unless asked for by name. Only a regular file of at most kMaxCsvBytes is read.
class CsvReader {
 public:
  CsvReader(const std::string& path, const std::vector<std::string>& expected) : path_(path) {
    try {
      in_.str(read_regular_file(path, kMaxCsvBytes));
    } catch (const std::runtime_error& e) {
      throw DatasetError(e.what());
    }
    std::string header;
    if (!std::getline(in_, header)) throw DatasetError(path + ":1: empty file, expected header");
    names_ = split(header);
    for (size_t i = 0; i < expected.size(); ++i) {
      if (i >= names_.size() || names_[i] != expected[i]) {
        std::string want;
        for (const auto& e : expected) want += (want.empty() ? "" : ",") + e;
        throw DatasetError(path + ":1: bad header '" + echoed(header) + "', expected '" + want + "'");
      }
    }
    columns_ = expected.size();
  }
  // The position of an optional extra column, or 0 if the header has none of that name.
  size_t column(const std::string& name) const {
    for (size_t i = columns_; i < names_.size(); ++i) {
      if (names_[i] == name) return i;
    }
    return 0;
  }
  bool next(std::vector<std::string>& fields) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      if (line.empty() || line == "\r") continue;
      fields = split(line);
      if (fields.size() < columns_) fail("expected " + std::to_string(columns_) + " fields, got " + std::to_string(fields.size()));
      return true;
    }
    return false;
  }
  int64_t integer(const std::string& text, const char* what) const {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size()) fail(std::string(what) + " '" + echoed(text) + "' is not an integer");
    if (errno == ERANGE) fail(std::string(what) + " '" + echoed(text) + "' does not fit in 64 bits");
    return v;
  }
  int64_t index(const std::string& text) const {
    const int64_t v = integer(text, "index");
    if (v < 0) fail("index " + echoed(text) + " is negative");
    return v;
  }
  double number(const std::string& text, const char* what) const {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || errno != 0 || end != text.c_str() + text.size() || !std::isfinite(v)) {
      fail(std::string(what) + " '" + echoed(text) + "' is not a finite number");
    }
    return v;
  }
  // A path column: relative, inside `root`, naming an existing regular file.
  std::string file(const std::string& root, const std::string& relative, const char* what) const {
    std::string full;
    try {
      full = confined_path(root, relative);
    } catch (const PathError& e) {
      fail(std::string(what) + " " + e.what());
    }
    if (!fs::exists(full)) fail(std::string(what) + " file '" + echoed(relative) + "' does not exist");
    if (!fs::is_regular_file(full)) fail(std::string(what) + " '" + echoed(relative) + "' is not a regular file");
    return relative;
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw DatasetError(path_ + ":" + std::to_string(line_) + ": " + message);
  }

 private:
  std::string path_;
  std::istringstream in_;
  std::vector<std::string> names_;
  size_t columns_ = 0;
  int64_t line_ = 1;  // the line last read, 1-based (the header is line 1)
};

template <class T>
T required(const YAML::Node& node, const std::string& key, const std::string& path) {
  const YAML::Node value = node[key];
  if (!value) throw DatasetError(path + ": missing key '" + key + "'");
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    throw DatasetError(path + ":" + std::to_string(value.Mark().line + 1) + ": '" + key + "' has a bad value");
  }
}

// A physical quantity: finite, and positive where `positive`.
double required_number(const YAML::Node& node, const std::string& key, const std::string& path, bool positive) {
  const double v = required<double>(node, key, path);
  if (!std::isfinite(v)) throw DatasetError(path + ": '" + key + "' must be finite");
  if (positive && !(v > 0)) throw DatasetError(path + ": '" + key + "' must be > 0");
  return v;
}

void write_png(const std::string& path, const cv::Mat& image) {
  try {
    write_png_atomically(path, image);
  } catch (const std::runtime_error& e) {
    throw DatasetError(e.what());
  }
}

// Refuses a PNG whose header does not promise a `type` image of the dataset's size.
void check_png_header(const std::string& path, const std::string& bytes, int type, const char* what,
                      const DatasetInfo& info) {
  PngHeader header;
  if (!parse_png_header(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), header)) throw DatasetError(path + ": cannot read " + what + " PNG: not a PNG file");
  if (header.width != static_cast<uint32_t>(info.width) || header.height != static_cast<uint32_t>(info.height)) {
    throw DatasetError(path + ": " + std::to_string(header.width) + "x" + std::to_string(header.height) +
                       " does not match dataset.yaml camera " + std::to_string(info.width) + "x" +
                       std::to_string(info.height));
  }
  if (header.bit_depth != (type == CV_16UC1 ? 16 : 8) || header.colour_type != 0) {
    throw DatasetError(path + ": " + what + " must be " + (type == CV_16UC1 ? "16-bit" : "8-bit") + " single-channel");
  }
}

// The first bytes of a file (enough for the PNG header).
std::string file_prefix(const std::string& path, size_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  bytes.resize(static_cast<size_t>(in.gcount()));
  return bytes;
}

// An output folder OutputFolder made (output_rule.hpp): its open manifest is all it holds.
bool empty_but_for_manifest(const fs::path& dir) {
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    if (entry.path().filename() != kManifestName) return false;
  }
  return !error;
}

}  // namespace

std::string frame_file(int64_t index) {
  char name[40];
  std::snprintf(name, sizeof(name), "%06lld.png", static_cast<long long>(index));
  return name;
}

Dataset Dataset::open(const std::string& dir) {
  Dataset d;
  d.dir_ = dir;
  const std::string meta = (fs::path(dir) / "dataset.yaml").string();
  if (!fs::exists(meta)) throw DatasetError(meta + ": missing (is '" + dir + "' a glassfuse dataset?)");
  fixed_file(dir, "dataset.yaml");
  YAML::Node root;
  try {
    root = load_yaml_file(meta);
  } catch (const YAML::Exception& e) {
    throw DatasetError(meta + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw DatasetError(meta + ": expected a map of keys");
  if (required<std::string>(root, "format", meta) != "glassfuse-dataset") throw DatasetError(meta + ": format is not 'glassfuse-dataset'");
  if (required<int>(root, "version", meta) != 1) throw DatasetError(meta + ": only version 1 is understood");
  // `camera:` may be absent only in a dataset without frames (a sonar-only import), checked below.
  if (const YAML::Node camera = root["camera"]) {
    if (!camera.IsMap()) throw DatasetError(meta + ": missing map 'camera'");
    d.info_.width = required<int>(camera, "width", meta);
    d.info_.height = required<int>(camera, "height", meta);
    if (d.info_.width <= 0 || d.info_.height <= 0) throw DatasetError(meta + ": camera width and height must be > 0");
    if (const std::string problem = image_size_problem(static_cast<uint64_t>(d.info_.width), static_cast<uint64_t>(d.info_.height));
        !problem.empty()) {
      throw DatasetError(meta + ": camera " + problem);
    }
    d.info_.intrinsics.fx = required_number(camera, "fx", meta, true);
    d.info_.intrinsics.fy = required_number(camera, "fy", meta, true);
    d.info_.intrinsics.cx = required_number(camera, "cx", meta, false);
    d.info_.intrinsics.cy = required_number(camera, "cy", meta, false);
  }
  d.info_.depth_scale = required_number(root, "depth_scale", meta, true);
  if (const YAML::Node sonar = root["sonar"]) {
    if (!sonar.IsMap()) throw DatasetError(meta + ": 'sonar' must be a map");
    d.info_.sonar_min_range = required_number(sonar, "min_range", meta, false);
    d.info_.sonar_max_range = required_number(sonar, "max_range", meta, true);
    d.info_.sonar_field_of_view = required_number(sonar, "field_of_view", meta, true);
    if (d.info_.sonar_min_range < 0 || d.info_.sonar_min_range >= d.info_.sonar_max_range) {
      throw DatasetError(meta + ": sonar needs 0 <= min_range < max_range");
    }
  } else {
    d.info_.sonar_limits_known = false;
  }
  if (const YAML::Node bag = root["bag"]) d.info_.bag = parse_bag_origin(bag, meta);

  CsvReader frames(fixed_file(dir, "frames.csv"), {"index", "stamp_ns", "depth", "gt_mask"});
  std::vector<std::string> f;
  // An optional gt_depth column (the simulator's) is found by name; other extras are ignored.
  const size_t gt_depth_column = frames.column("gt_depth");
  const size_t amplitude_column = frames.column("amplitude");
  std::unordered_map<int64_t, int64_t> seen;  // index -> position, to refuse duplicates
  while (frames.next(f)) {
    if (!d.info_.has_camera()) throw DatasetError(meta + ": missing map 'camera' (frames.csv has frames)");
    DatasetFrame frame;
    frame.index = frames.index(f[0]);
    frame.stamp_ns = frames.integer(f[1], "stamp_ns");
    if (!seen.emplace(frame.index, static_cast<int64_t>(d.frames_.size())).second) {
      frames.fail("index " + echoed(f[0]) + " appears twice (result files are named by index)");
    }
    if (f[2].empty()) frames.fail("empty depth path");
    frame.depth = frames.file(dir, f[2], "depth");
    if (!f[3].empty()) frame.gt_mask = frames.file(dir, f[3], "gt_mask");
    if (gt_depth_column > 0 && gt_depth_column < f.size() && !f[gt_depth_column].empty()) {
      frame.gt_depth = frames.file(dir, f[gt_depth_column], "gt_depth");
    }
    if (amplitude_column > 0 && amplitude_column < f.size() && !f[amplitude_column].empty()) {
      frame.amplitude = frames.file(dir, f[amplitude_column], "amplitude");
    }
    // Headers now, so a bad image is refused before any output exists, not at frame 500.
    const auto check = [&](const std::string& relative, int type, const char* what) {
      if (relative.empty()) return;
      const std::string path = (fs::path(dir) / relative).string();
      check_png_header(path, file_prefix(path, 33), type, what, d.info_);
    };
    check(frame.depth, CV_16UC1, "depth");
    check(frame.gt_mask, CV_8UC1, "gt_mask");
    check(frame.gt_depth, CV_16UC1, "gt_depth");
    check(frame.amplitude, CV_16UC1, "amplitude");
    d.frames_.push_back(frame);
  }
  const auto sonar_path = fs::path(dir) / "sonar.csv";
  if (fs::exists(fs::symlink_status(sonar_path))) {
    CsvReader sonar(fixed_file(dir, "sonar.csv"), {"stamp_ns", "range_m"});
    while (sonar.next(f)) d.sonar_.push_back({sonar.integer(f[0], "stamp_ns"), sonar.number(f[1], "range_m")});
  }
  const auto poses_path = fs::path(dir) / "poses.csv";
  if (fs::exists(fs::symlink_status(poses_path))) {
    CsvReader poses(fixed_file(dir, "poses.csv"), {"stamp_ns", "x", "y", "z", "qx", "qy", "qz", "qw"});
    while (poses.next(f)) {
      CameraPose pose;
      pose.stamp_ns = poses.integer(f[0], "stamp_ns");
      pose.position = {poses.number(f[1], "x"), poses.number(f[2], "y"), poses.number(f[3], "z")};
      pose.orientation = Eigen::Quaterniond(poses.number(f[7], "qw"), poses.number(f[4], "qx"), poses.number(f[5], "qy"),
                                            poses.number(f[6], "qz"));
      if (!valid_pose(pose)) poses.fail("pose is not finite or its quaternion is not unit length");
      if (!d.poses_.empty() && pose.stamp_ns < d.poses_.back().stamp_ns) poses.fail("stamps must not decrease");
      pose.orientation.normalize();
      d.poses_.push_back(pose);
    }
  }
  return d;
}

cv::Mat Dataset::load_image(const std::string& relative, int type, const char* what) const {
  const std::string path = (fs::path(dir_) / relative).string();
  std::string bytes;
  try {
    bytes = read_regular_file(confined_path(dir_, relative), kMaxImageBytes);
  } catch (const std::runtime_error& e) {
    throw DatasetError(path + ": cannot read " + what + " PNG: " + e.what());
  }
  const char* depth_name = type == CV_16UC1 ? "16-bit" : "8-bit";
  check_png_header(path, bytes, type, what, info_);
  const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1, bytes.data());
  cv::Mat image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw DatasetError(path + ": cannot read " + what + " PNG: corrupt data");
  if (image.type() != type || image.cols != info_.width || image.rows != info_.height) {
    throw DatasetError(path + ": " + what + " must be " + depth_name + " single-channel " + std::to_string(info_.width) +
                       "x" + std::to_string(info_.height));
  }
  return image;
}

cv::Mat Dataset::load_depth(size_t i) const {
  cv::Mat raw = load_image(frames_.at(i).depth, CV_16UC1, "depth");
  if (std::abs(info_.depth_scale - 0.001) < 1e-12) return raw;
  cv::Mat metres;
  raw.convertTo(metres, CV_32FC1, info_.depth_scale);
  return metres;
}

cv::Mat Dataset::load_gt_mask(size_t i) const {
  return frames_.at(i).gt_mask.empty() ? cv::Mat() : load_image(frames_.at(i).gt_mask, CV_8UC1, "gt_mask");
}

cv::Mat Dataset::load_gt_depth_mm(size_t i) const {
  return frames_.at(i).gt_depth.empty() ? cv::Mat() : load_image(frames_.at(i).gt_depth, CV_16UC1, "gt_depth");
}

cv::Mat Dataset::load_amplitude(size_t i) const {
  return frames_.at(i).amplitude.empty() ? cv::Mat() : load_image(frames_.at(i).amplitude, CV_16UC1, "amplitude");
}

SonarReading Dataset::sonar_reading(const SonarRow& row) const {
  SonarReading r;
  r.range_m = row.range_m;
  r.stamp_ns = row.stamp_ns;
  r.min_range_m = info_.sonar_min_range;
  r.max_range_m = info_.sonar_max_range;
  return r;
}

void require_depth_frames(const Dataset& dataset, const std::string& command) {
  if (!dataset.frames().empty()) return;
  throw DatasetError(dataset.dir() + ": no depth frames" +
                     (dataset.info().has_camera() ? std::string() : std::string(" and no camera (a sonar-only dataset)")) +
                     ": nothing for " + command + " to do");
}

namespace {

std::string dataset_yaml(const DatasetInfo& info) {
  std::ostringstream meta;
  meta.precision(10);
  meta << "format: glassfuse-dataset\nversion: 1\n";
  if (info.has_camera()) {
    meta << "camera: {width: " << info.width << ", height: " << info.height << ", fx: " << info.intrinsics.fx
         << ", fy: " << info.intrinsics.fy << ", cx: " << info.intrinsics.cx << ", cy: " << info.intrinsics.cy << "}\n";
  }
  meta << "depth_scale: " << info.depth_scale << "\n";
  if (info.sonar_limits_known) {
    meta << "sonar: {min_range: " << info.sonar_min_range << ", max_range: " << info.sonar_max_range
         << ", field_of_view: " << info.sonar_field_of_view << "}\n";
  }
  if (!info.bag.empty()) {
    YAML::Emitter bag;
    bag << YAML::BeginMap;
    emit_bag_origin(bag, info.bag);
    bag << YAML::EndMap;
    meta << bag.c_str() << "\n";
  }
  return meta.str();
}

void write_dataset_yaml(const std::string& dir, const DatasetInfo& info) {
  try {
    write_file_atomically((fs::path(dir) / "dataset.yaml").string(), dataset_yaml(info));
  } catch (const std::runtime_error& e) {
    throw DatasetError(e.what());
  }
}

}  // namespace

DatasetWriter::DatasetWriter(const std::string& dir, const DatasetInfo& info) : dir_(dir), info_(info) {
  // depth/, gt/ and gt_depth/ appear with their first image: a recording without truth has none
  // (empty folders read as "truth missing"), a sonar-only import no depth/.
  fs::create_directories(dir);
  write_dataset_yaml(dir, info);
}

void DatasetWriter::set_bag(const BagOrigin& bag) {
  info_.bag = bag;
  rewrite_info_ = true;
}

void DatasetWriter::add_frame(int64_t index, int64_t stamp_ns, const cv::Mat& depth_mm, const cv::Mat& gt_mask,
                              const cv::Mat& gt_depth_mm, const cv::Mat& amplitude) {
  if (!amplitude.empty() && (amplitude.type() != CV_16UC1 || amplitude.size() != depth_mm.size())) {
    throw DatasetError(dir_ + ": frame " + std::to_string(index) + ": amplitude must be 16-bit single-channel " +
                       std::to_string(depth_mm.cols) + "x" + std::to_string(depth_mm.rows) + " (the depth's size)");
  }
  DatasetFrame f;
  f.index = index;
  f.stamp_ns = stamp_ns;
  f.depth = "depth/" + frame_file(index);
  if (frames_.empty()) fs::create_directories(fs::path(dir_) / "depth");
  write_png((fs::path(dir_) / f.depth).string(), depth_mm);
  if (!gt_mask.empty()) {
    f.gt_mask = "gt/" + frame_file(index);
    fs::create_directories(fs::path(dir_) / "gt");
    write_png((fs::path(dir_) / f.gt_mask).string(), gt_mask);
  }
  if (!gt_depth_mm.empty()) {
    f.gt_depth = "gt_depth/" + frame_file(index);
    fs::create_directories(fs::path(dir_) / "gt_depth");
    write_png((fs::path(dir_) / f.gt_depth).string(), gt_depth_mm);
  }
  if (!amplitude.empty()) {
    if (!has_amplitude_) fs::create_directories(fs::path(dir_) / "amplitude");  // only datasets that have one
    has_amplitude_ = true;
    f.amplitude = "amplitude/" + frame_file(index);
    write_png((fs::path(dir_) / f.amplitude).string(), amplitude);
  }
  frames_.push_back(f);
}

void DatasetWriter::add_sonar(int64_t stamp_ns, double range_m) { sonar_.push_back({stamp_ns, range_m}); }

void DatasetWriter::add_pose(const CameraPose& pose) { poses_.push_back(pose); }

void DatasetWriter::close() {
  std::ostringstream frames;
  // The amplitude column only when some frame has one: depth-only datasets stay as they were.
  frames << "index,stamp_ns,depth,gt_mask,gt_depth" << (has_amplitude_ ? ",amplitude" : "") << '\n';
  for (const auto& f : frames_) {
    frames << f.index << ',' << f.stamp_ns << ',' << f.depth << ',' << f.gt_mask << ',' << f.gt_depth;
    if (has_amplitude_) frames << ',' << f.amplitude;
    frames << '\n';
  }
  std::ostringstream sonar;
  sonar << "stamp_ns,range_m\n";
  sonar.precision(6);
  for (const auto& s : sonar_) sonar << s.stamp_ns << ',' << std::fixed << s.range_m << '\n';
  std::string poses_text;
  if (!poses_.empty()) {
    std::ostringstream poses;
    poses << "stamp_ns,x,y,z,qx,qy,qz,qw\n";
    poses.precision(9);
    for (const auto& p : poses_) {
      const auto& q = p.orientation;
      poses << p.stamp_ns << ',' << p.position.x() << ',' << p.position.y() << ',' << p.position.z() << ',' << q.x()
            << ',' << q.y() << ',' << q.z() << ',' << q.w() << '\n';
    }
    poses_text = poses.str();
  }
  try {
    write_file_atomically((fs::path(dir_) / "sonar.csv").string(), sonar.str());
    if (!poses_text.empty()) write_file_atomically((fs::path(dir_) / "poses.csv").string(), poses_text);
    write_file_atomically((fs::path(dir_) / "frames.csv").string(), frames.str());
    if (rewrite_info_) write_file_atomically((fs::path(dir_) / "dataset.yaml").string(), dataset_yaml(info_));
  } catch (const std::runtime_error& e) {
    throw DatasetError(e.what());
  }
}

namespace {
const char* const kResultColumns = "index,stamp_ns,fused,mask,detections,processing_us";
}

struct ResultWriter::Impl {
  std::string dir;
  bool source_images = false;
  size_t extra_columns = 0;
  std::unique_ptr<AppendOnlyFile> rows_file;
  std::unordered_set<int64_t> written;
};

ResultWriter::ResultWriter(const std::string& dir, const std::vector<std::string>& extra_columns, bool source_images)
    : impl_(std::make_unique<Impl>()) {
  impl_->dir = dir;
  impl_->source_images = source_images;
  impl_->extra_columns = extra_columns.size();
  std::string header = kResultColumns;
  if (source_images) header += ",source";
  for (const auto& c : extra_columns) header += "," + c;
  header += "\n";
  fs::path target = fs::path(dir).lexically_normal();
  if (!target.has_filename() && target.has_parent_path()) target = target.parent_path();  // "res/" is "res"
  std::error_code error;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), error);
  // The whole skeleton (fused/, mask/, frames.csv with its header) is made under a temporary
  // sibling name and renamed into place, so `dir` is never a folder without frames.csv. rename(2)
  // replaces an empty folder; a folder that cannot be replaced (the working directory, a mount
  // point) is filled in place, the header still appearing atomically.
  const fs::path staging = target.parent_path() / ("." + target.filename().string() + ".glassfuse-new");
  fs::remove_all(staging, error);
  bool staged = false;
  try {
    for (const char* sub : {"fused", "mask"}) fs::create_directories(staging / sub);
    if (source_images) fs::create_directories(staging / "source");
    write_file_atomically((staging / "frames.csv").string(), header);
    staged = ::rename(staging.c_str(), target.c_str()) == 0;
  } catch (const std::exception&) {
    staged = false;
  }
  if (!staged) {
    fs::remove_all(staging, error);
    if (fs::exists(target) && !empty_but_for_manifest(target)) {
      throw DatasetError(dir + ": exists and is not empty (a result folder is written into a new or empty folder)");
    }
    try {
      for (const char* sub : {"fused", "mask"}) fs::create_directories(target / sub);
      if (source_images) fs::create_directories(target / "source");
      write_file_atomically((target / "frames.csv").string(), header);
    } catch (const std::exception& e) {
      throw DatasetError(dir + ": cannot create the result folder: " + e.what());
    }
  }
  try {
    impl_->rows_file = std::make_unique<AppendOnlyFile>((target / "frames.csv").string());
  } catch (const std::runtime_error& e) {
    throw DatasetError(e.what());
  }
}

ResultWriter::~ResultWriter() = default;

void ResultWriter::add(int64_t index, int64_t stamp_ns, const cv::Mat& fused_mm, const cv::Mat& mask, int detections,
                       uint32_t processing_us, const std::vector<std::string>& extra, const cv::Mat& source) {
  if (!impl_->rows_file) throw DatasetError(impl_->dir + ": result folder already closed");
  if (!source.empty() && !impl_->source_images) throw DatasetError(impl_->dir + ": a source image without a source column");
  if (extra.size() != impl_->extra_columns) throw DatasetError(impl_->dir + ": wrong number of extra column values");
  if (!impl_->written.insert(index).second) {
    throw DatasetError(impl_->dir + ": frame index " + std::to_string(index) + " written twice (refused, not overwritten)");
  }
  const std::string fused = "fused/" + frame_file(index), mask_path = "mask/" + frame_file(index);
  write_png((fs::path(impl_->dir) / fused).string(), fused_mm);
  write_png((fs::path(impl_->dir) / mask_path).string(), mask);
  std::string row = std::to_string(index) + ',' + std::to_string(stamp_ns) + ',' + fused + ',' + mask_path + ',' +
                    std::to_string(detections) + ',' + std::to_string(processing_us);
  if (impl_->source_images) {
    std::string source_path;
    if (!source.empty()) {
      source_path = "source/" + frame_file(index);
      write_png((fs::path(impl_->dir) / source_path).string(), source);
    }
    row += "," + source_path;
  }
  for (const auto& value : extra) row += "," + value;
  try {
    impl_->rows_file->append_line(row);
  } catch (const std::runtime_error& e) {
    throw DatasetError(e.what());
  }
}

size_t ResultWriter::rows() const { return impl_->written.size(); }

void ResultWriter::close() { impl_->rows_file.reset(); }

std::vector<ResultFrame> read_result(const std::string& dir) {
  CsvReader csv(fixed_file(dir, "frames.csv"), {"index", "stamp_ns", "fused", "mask", "detections", "processing_us"});
  const size_t seq_column = csv.column("seq"), run_column = csv.column("run"), source_column = csv.column("source");
  std::vector<ResultFrame> out;
  std::vector<std::string> f;
  while (csv.next(f)) {
    ResultFrame r;
    r.index = csv.index(f[0]);
    r.stamp_ns = csv.integer(f[1], "stamp_ns");
    r.fused = csv.file(dir, f[2], "fused");
    r.mask = csv.file(dir, f[3], "mask");
    r.detections = static_cast<int>(csv.integer(f[4], "detections"));
    r.processing_us = static_cast<uint32_t>(csv.integer(f[5], "processing_us"));
    if (source_column > 0 && source_column < f.size() && !f[source_column].empty()) {
      r.source = csv.file(dir, f[source_column], "source");
    }
    if (seq_column > 0 && seq_column < f.size()) r.seq = csv.integer(f[seq_column], "seq");
    if (run_column > 0 && run_column < f.size()) r.run = csv.integer(f[run_column], "run");
    out.push_back(r);
  }
  return out;
}

}  // namespace glassfuse::io
