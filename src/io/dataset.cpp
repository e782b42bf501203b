#include "glassfuse/io/dataset.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

namespace glassfuse::io {

namespace fs = std::filesystem;

namespace {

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

// A CSV file with a header whose first columns must be `expected`; extra columns are ignored.
class CsvReader {
 public:
  CsvReader(const std::string& path, const std::vector<std::string>& expected) : path_(path), in_(path) {
    if (!in_) throw DatasetError(path + ": cannot open");
    std::string header;
    if (!std::getline(in_, header)) throw DatasetError(path + ":1: empty file, expected header");
    const auto names = split(header);
    for (size_t i = 0; i < expected.size(); ++i) {
      if (i >= names.size() || names[i] != expected[i]) {
        std::string want;
        for (const auto& e : expected) want += (want.empty() ? "" : ",") + e;
        throw DatasetError(path + ":1: bad header '" + header + "', expected '" + want + "'");
      }
    }
    columns_ = expected.size();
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
    if (text.empty() || errno != 0 || end != text.c_str() + text.size()) fail(std::string(what) + " '" + text + "' is not an integer");
    return v;
  }
  double number(const std::string& text, const char* what) const {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || errno != 0 || end != text.c_str() + text.size()) fail(std::string(what) + " '" + text + "' is not a number");
    return v;
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw DatasetError(path_ + ":" + std::to_string(line_) + ": " + message);
  }

 private:
  std::string path_;
  std::ifstream in_;
  size_t columns_ = 0;
  int line_ = 1;  // the line last read, 1-based (the header is line 1)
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

void write_png(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image)) throw DatasetError(path + ": cannot write");
}

}  // namespace

std::string frame_file(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", index);
  return name;
}

Dataset Dataset::open(const std::string& dir) {
  Dataset d;
  d.dir_ = dir;
  const std::string meta = (fs::path(dir) / "dataset.yaml").string();
  if (!fs::exists(meta)) throw DatasetError(meta + ": missing (is '" + dir + "' a glassfuse dataset?)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(meta);
  } catch (const YAML::Exception& e) {
    throw DatasetError(meta + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (required<std::string>(root, "format", meta) != "glassfuse-dataset") throw DatasetError(meta + ": format is not 'glassfuse-dataset'");
  if (required<int>(root, "version", meta) != 1) throw DatasetError(meta + ": only version 1 is understood");
  const YAML::Node camera = root["camera"];
  if (!camera || !camera.IsMap()) throw DatasetError(meta + ": missing map 'camera'");
  d.info_.width = required<int>(camera, "width", meta);
  d.info_.height = required<int>(camera, "height", meta);
  d.info_.intrinsics.fx = required<double>(camera, "fx", meta);
  d.info_.intrinsics.fy = required<double>(camera, "fy", meta);
  d.info_.intrinsics.cx = required<double>(camera, "cx", meta);
  d.info_.intrinsics.cy = required<double>(camera, "cy", meta);
  if (d.info_.width <= 0 || d.info_.height <= 0) throw DatasetError(meta + ": camera width and height must be > 0");
  d.info_.depth_scale = required<double>(root, "depth_scale", meta);
  if (!(d.info_.depth_scale > 0)) throw DatasetError(meta + ": depth_scale must be > 0");
  if (const YAML::Node sonar = root["sonar"]) {
    d.info_.sonar_min_range = required<double>(sonar, "min_range", meta);
    d.info_.sonar_max_range = required<double>(sonar, "max_range", meta);
    d.info_.sonar_field_of_view = required<double>(sonar, "field_of_view", meta);
  }

  CsvReader frames((fs::path(dir) / "frames.csv").string(), {"index", "stamp_ns", "depth", "gt_mask"});
  std::vector<std::string> f;
  // An optional gt_depth column (the simulator's) is found by name; other extras are ignored.
  {
    std::ifstream header_in((fs::path(dir) / "frames.csv").string());
    std::string header;
    std::getline(header_in, header);
    const auto names = split(header);
    size_t gt_depth_column = 0;
    for (size_t i = 4; i < names.size(); ++i) {
      if (names[i] == "gt_depth") gt_depth_column = i;
    }
    while (frames.next(f)) {
      DatasetFrame frame;
      frame.index = static_cast<int>(frames.integer(f[0], "index"));
      frame.stamp_ns = frames.integer(f[1], "stamp_ns");
      frame.depth = f[2];
      frame.gt_mask = f[3];
      if (gt_depth_column > 0 && gt_depth_column < f.size()) frame.gt_depth = f[gt_depth_column];
      if (frame.depth.empty()) frames.fail("empty depth path");
      if (!fs::exists(fs::path(dir) / frame.depth)) frames.fail("depth file '" + frame.depth + "' does not exist");
      if (!frame.gt_mask.empty() && !fs::exists(fs::path(dir) / frame.gt_mask)) frames.fail("gt_mask file '" + frame.gt_mask + "' does not exist");
      d.frames_.push_back(frame);
    }
  }
  const auto sonar_path = fs::path(dir) / "sonar.csv";
  if (fs::exists(sonar_path)) {
    CsvReader sonar(sonar_path.string(), {"stamp_ns", "range_m"});
    while (sonar.next(f)) d.sonar_.push_back({sonar.integer(f[0], "stamp_ns"), sonar.number(f[1], "range_m")});
  }
  const auto poses_path = fs::path(dir) / "poses.csv";
  if (fs::exists(poses_path)) {
    CsvReader poses(poses_path.string(), {"stamp_ns", "x", "y", "z", "qx", "qy", "qz", "qw"});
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
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw DatasetError(path + ": cannot read " + what + " PNG");
  if (image.type() != type) {
    throw DatasetError(path + ": " + what + " must be " + (type == CV_16UC1 ? "16-bit" : "8-bit") + " single-channel");
  }
  if (image.cols != info_.width || image.rows != info_.height) {
    throw DatasetError(path + ": " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                       " does not match dataset.yaml camera " + std::to_string(info_.width) + "x" +
                       std::to_string(info_.height));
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

SonarReading Dataset::sonar_reading(const SonarRow& row) const {
  SonarReading r;
  r.range_m = row.range_m;
  r.stamp_ns = row.stamp_ns;
  r.min_range_m = info_.sonar_min_range;
  r.max_range_m = info_.sonar_max_range;
  return r;
}

DatasetWriter::DatasetWriter(const std::string& dir, const DatasetInfo& info) : dir_(dir) {
  for (const char* sub : {"depth", "gt", "gt_depth"}) fs::create_directories(fs::path(dir) / sub);
  std::ofstream meta((fs::path(dir) / "dataset.yaml").string());
  meta.precision(10);
  meta << "format: glassfuse-dataset\nversion: 1\n"
       << "camera: {width: " << info.width << ", height: " << info.height << ", fx: " << info.intrinsics.fx
       << ", fy: " << info.intrinsics.fy << ", cx: " << info.intrinsics.cx << ", cy: " << info.intrinsics.cy << "}\n"
       << "depth_scale: " << info.depth_scale << "\n"
       << "sonar: {min_range: " << info.sonar_min_range << ", max_range: " << info.sonar_max_range
       << ", field_of_view: " << info.sonar_field_of_view << "}\n";
  if (!meta) throw DatasetError((fs::path(dir) / "dataset.yaml").string() + ": cannot write");
}

void DatasetWriter::add_frame(int index, int64_t stamp_ns, const cv::Mat& depth_mm, const cv::Mat& gt_mask,
                              const cv::Mat& gt_depth_mm) {
  DatasetFrame f;
  f.index = index;
  f.stamp_ns = stamp_ns;
  f.depth = "depth/" + frame_file(index);
  write_png((fs::path(dir_) / f.depth).string(), depth_mm);
  if (!gt_mask.empty()) {
    f.gt_mask = "gt/" + frame_file(index);
    write_png((fs::path(dir_) / f.gt_mask).string(), gt_mask);
  }
  if (!gt_depth_mm.empty()) {
    f.gt_depth = "gt_depth/" + frame_file(index);
    write_png((fs::path(dir_) / f.gt_depth).string(), gt_depth_mm);
  }
  frames_.push_back(f);
}

void DatasetWriter::add_sonar(int64_t stamp_ns, double range_m) { sonar_.push_back({stamp_ns, range_m}); }

void DatasetWriter::add_pose(const CameraPose& pose) { poses_.push_back(pose); }

void DatasetWriter::close() {
  std::ofstream frames((fs::path(dir_) / "frames.csv").string());
  frames << "index,stamp_ns,depth,gt_mask,gt_depth\n";
  for (const auto& f : frames_) frames << f.index << ',' << f.stamp_ns << ',' << f.depth << ',' << f.gt_mask << ',' << f.gt_depth << '\n';
  std::ofstream sonar((fs::path(dir_) / "sonar.csv").string());
  sonar << "stamp_ns,range_m\n";
  sonar.precision(6);
  for (const auto& s : sonar_) sonar << s.stamp_ns << ',' << std::fixed << s.range_m << '\n';
  if (!frames || !sonar) throw DatasetError(dir_ + ": cannot write frames.csv / sonar.csv");
  if (poses_.empty()) return;
  std::ofstream poses((fs::path(dir_) / "poses.csv").string());
  poses << "stamp_ns,x,y,z,qx,qy,qz,qw\n";
  poses.precision(9);
  for (const auto& p : poses_) {
    const auto& q = p.orientation;
    poses << p.stamp_ns << ',' << p.position.x() << ',' << p.position.y() << ',' << p.position.z() << ',' << q.x() << ','
          << q.y() << ',' << q.z() << ',' << q.w() << '\n';
  }
  if (!poses) throw DatasetError(dir_ + "/poses.csv: cannot write");
}

ResultWriter::ResultWriter(const std::string& dir) : dir_(dir) {
  for (const char* sub : {"fused", "mask"}) fs::create_directories(fs::path(dir) / sub);
}

namespace {
bool any_source(const std::vector<ResultFrame>& frames) {
  for (const auto& r : frames) {
    if (!r.source.empty()) return true;
  }
  return false;
}
}  // namespace

ResultWriter::~ResultWriter() {
  if (closed_) return;
  try {
    close();
  } catch (...) {
    // Destructors must not throw; close() explicitly to see the error.
  }
}

void ResultWriter::add(int index, int64_t stamp_ns, const cv::Mat& fused_mm, const cv::Mat& mask, int detections,
                       uint32_t processing_us, const cv::Mat& source) {
  ResultFrame r{index, stamp_ns, "fused/" + frame_file(index), "mask/" + frame_file(index), {}, detections, processing_us};
  write_png((fs::path(dir_) / r.fused).string(), fused_mm);
  write_png((fs::path(dir_) / r.mask).string(), mask);
  if (!source.empty()) {
    fs::create_directories(fs::path(dir_) / "source");
    r.source = "source/" + frame_file(index);
    write_png((fs::path(dir_) / r.source).string(), source);
  }
  frames_.push_back(r);
}

void ResultWriter::close() {
  closed_ = true;
  std::ofstream out((fs::path(dir_) / "frames.csv").string());
  const bool sources = any_source(frames_);
  out << "index,stamp_ns,fused,mask,detections,processing_us" << (sources ? ",source" : "") << "\n";
  for (const auto& r : frames_) {
    out << r.index << ',' << r.stamp_ns << ',' << r.fused << ',' << r.mask << ',' << r.detections << ',' << r.processing_us;
    if (sources) out << ',' << r.source;
    out << '\n';
  }
  if (!out) throw DatasetError(dir_ + "/frames.csv: cannot write");
}

std::vector<ResultFrame> read_result(const std::string& dir) {
  CsvReader csv((fs::path(dir) / "frames.csv").string(), {"index", "stamp_ns", "fused", "mask", "detections", "processing_us"});
  std::vector<ResultFrame> out;
  std::vector<std::string> f;
  while (csv.next(f)) {
    ResultFrame r;
    r.index = static_cast<int>(csv.integer(f[0], "index"));
    r.stamp_ns = csv.integer(f[1], "stamp_ns");
    r.fused = f[2];
    r.mask = f[3];
    r.detections = static_cast<int>(csv.integer(f[4], "detections"));
    r.processing_us = static_cast<uint32_t>(csv.integer(f[5], "processing_us"));
    if (f.size() > 6 && !f[6].empty() && fs::exists(fs::path(dir) / f[6])) r.source = f[6];
    if (!fs::exists(fs::path(dir) / r.mask)) csv.fail("mask file '" + r.mask + "' does not exist");
    out.push_back(r);
  }
  return out;
}

}  // namespace glassfuse::io
