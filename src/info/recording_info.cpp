#include "glassfuse/info/recording_info.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/map_file.hpp"
#include "glassfuse/ros/bag_reader.hpp"

namespace glassfuse::info {

namespace fs = std::filesystem;

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string bytes_text(uint64_t n) {
  if (n >= (uint64_t{1} << 30)) return fixed(static_cast<double>(n) / (1 << 30), 2) + " GiB";
  if (n >= (uint64_t{1} << 20)) return fixed(static_cast<double>(n) / (1 << 20), 1) + " MiB";
  if (n >= 1024) return fixed(static_cast<double>(n) / 1024, 1) + " KiB";
  return std::to_string(n) + " B";
}

void span_add(Span& s, int64_t stamp_ns) {
  if (s.count == 0 || stamp_ns < s.first_ns) s.first_ns = stamp_ns;
  if (s.count == 0 || stamp_ns > s.last_ns) s.last_ns = stamp_ns;
  ++s.count;
}

std::string span_text(const Span& s, const char* unit) {
  if (s.count == 0) return std::string("0 ") + unit;
  std::string t = std::to_string(s.count) + " " + unit + ", " + time_text(s.first_ns) + " to " + time_text(s.last_ns) +
                  " (" + fixed(s.seconds(), 3) + " s";
  if (s.rate_hz() > 0) t += ", " + fixed(s.rate_hz(), 2) + " Hz";
  return t + ")";
}

bool has_fused_header(const fs::path& frames_csv) {
  std::ifstream in(frames_csv);
  std::string header;
  std::getline(in, header);
  return header.rfind("index,stamp_ns,fused,mask", 0) == 0;
}

// The lines every folder starts with; the frames line is left open for more.
std::string folder_head(const std::string& path, const char* kind, const std::string& made_by, const Span& frames) {
  return "path:      " + path + "\nkind:      " + kind + " folder (docs/dataset.md)\nmade by:   " + made_by +
         "\nframes:    " + span_text(frames, "frames");
}

}  // namespace

std::string time_text(int64_t stamp_ns) {
  // Stamps before 2000 are a simulation's or a sensor's own clock: seconds, not a date.
  constexpr int64_t kYear2000Ns = 946684800LL * 1000000000LL;
  if (stamp_ns < kYear2000Ns) return fixed(static_cast<double>(stamp_ns) * 1e-9, 3) + " s";
  const std::time_t seconds = static_cast<std::time_t>(stamp_ns / 1000000000LL);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buf[64];
  std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M:%S", &tm);
  char ms[16];
  std::snprintf(ms, sizeof(ms), ".%03d", static_cast<int>((stamp_ns % 1000000000LL) / 1000000LL));
  return std::string(buf) + ms + " UTC";
}

BagSummary summarize_bag(const std::string& path, const std::function<void(double)>& progress) {
  const auto reader = ros::open_bag(path);
  BagSummary s;
  s.path = reader->path();
  s.format = reader->format();
  std::error_code ec;
  s.bytes = fs::file_size(s.path, ec);
  if (ec) s.bytes = 0;
  // Keyed by name and type: several publishers of one topic are one row, as in rosbag info.
  std::map<std::pair<std::string, std::string>, TopicSummary> rows;
  const auto row_of = [&rows](const ros::TopicInfo& t) -> TopicSummary& {
    auto& row = rows[{t.name, t.type}];
    row.name = t.name;
    row.type = t.type;
    return row;
  };
  for (const auto& t : reader->topics()) row_of(t).stated += t.message_count;
  s.damage = reader->damage();
  ros::BagMessage m;
  uint64_t since_progress = 0;
  try {
    while (reader->next(m)) {
      TopicSummary& t = row_of(*m.topic);
      if (t.messages == 0 || m.log_time_ns < t.first_ns) t.first_ns = m.log_time_ns;
      if (t.messages == 0 || m.log_time_ns > t.last_ns) t.last_ns = m.log_time_ns;
      if (s.messages == 0 || m.log_time_ns < s.start_ns) s.start_ns = m.log_time_ns;
      if (s.messages == 0 || m.log_time_ns > s.end_ns) s.end_ns = m.log_time_ns;
      ++t.messages;
      ++s.messages;
      if (progress && ++since_progress == 256) {
        since_progress = 0;
        progress(reader->progress());
      }
    }
  } catch (const ros::BagError& e) {
    s.damage = e.what();  // what was read before the damage is still worth showing
  }
  if (progress) progress(1.0);
  for (auto& [key, t] : rows) s.topics.push_back(t);
  return s;
}

std::string bag_text(const BagSummary& b) {
  std::ostringstream o;
  o << "path:      " << b.path << "\n"
    << "format:    " << b.format << "\n"
    << "size:      " << bytes_text(b.bytes) << "\n"
    << "messages:  " << b.messages << "\n";
  if (b.messages > 0) {
    // Seconds since the epoch as rosbag info gives them, cut (not rounded) to the date's milliseconds.
    const auto epoch_seconds = [](int64_t ns) {
      char text[48];
      std::snprintf(text, sizeof text, "%lld.%03lld", static_cast<long long>(ns / 1000000000LL),
                    static_cast<long long>(ns % 1000000000LL / 1000000LL));
      return std::string(text);
    };
    o << "duration:  " << fixed(static_cast<double>(b.end_ns - b.start_ns) * 1e-9, 3) << " s\n"
      << "start:     " << time_text(b.start_ns) << " (" << epoch_seconds(b.start_ns) << ")\n"
      << "end:       " << time_text(b.end_ns) << " (" << epoch_seconds(b.end_ns) << ")\n";
  }
  o << "topics:    " << b.topics.size() << "\n";
  size_t name_width = 5, type_width = 4, count_width = 5;
  for (const auto& t : b.topics) {
    name_width = std::max(name_width, t.name.size());
    type_width = std::max(type_width, t.type.size());
    count_width = std::max(count_width, std::to_string(t.messages).size());
  }
  for (const auto& t : b.topics) {
    const std::string count = std::to_string(t.messages);
    o << "  " << t.name << std::string(name_width - t.name.size() + 2, ' ') << std::string(count_width - count.size(), ' ')
      << count << (t.messages == 1 ? " msg   " : " msgs  ") << t.type;
    const double seconds = static_cast<double>(t.last_ns - t.first_ns) * 1e-9;
    if (t.messages > 1 && seconds > 0) {
      o << std::string(type_width - t.type.size() + 2, ' ') << fixed(static_cast<double>(t.messages - 1) / seconds, 2) << " Hz";
    }
    // The file's index disagreeing with its messages is worth a line (a bag written by a crashing recorder).
    if (t.stated != 0 && t.stated != t.messages) o << "  (the index states " << t.stated << ")";
    o << "\n";
  }
  if (!b.damage.empty()) o << "damaged:   " << b.damage << " (counts are of the messages before the damage)\n";
  return o.str();
}

DatasetSummary summarize_dataset(const std::string& dir) {
  const io::Dataset d = io::Dataset::open(dir);
  DatasetSummary s;
  s.path = dir;
  const auto& info = d.info();
  s.info = info;
  for (const auto& f : d.frames()) {
    if (s.frames.count == 0 || f.index < s.first_index) s.first_index = f.index;
    if (s.frames.count == 0 || f.index > s.last_index) s.last_index = f.index;
    span_add(s.frames, f.stamp_ns);
    s.truth_masks += f.gt_mask.empty() ? 0 : 1;
    s.truth_depths += f.gt_depth.empty() ? 0 : 1;
  }
  for (const auto& r : d.sonar()) {
    span_add(s.sonar, r.stamp_ns);
    if (r.range_m >= info.sonar_max_range) continue;  // the sensor's "no echo"
    if (s.sonar_echoes == 0 || r.range_m < s.nearest_echo_m) s.nearest_echo_m = r.range_m;
    if (s.sonar_echoes == 0 || r.range_m > s.farthest_echo_m) s.farthest_echo_m = r.range_m;
    ++s.sonar_echoes;
  }
  for (const auto& p : d.poses()) span_add(s.poses, p.stamp_ns);
  s.truth_table = fs::is_regular_file(fs::path(dir) / "truth.csv");
  s.scene = fs::is_regular_file(fs::path(dir) / "scene.yaml");
  // dataset.yaml names no maker; the simulator is the one writer of scene.yaml and truth.csv.
  if (s.scene || s.truth_table) {
    s.made_by = "glassfuse simulate (it alone writes scene.yaml and truth.csv)";
  } else if (s.truth_masks > 0) {
    s.made_by = "a labelled recording (truth masks, no scene.yaml or truth.csv)";
  } else {
    s.made_by = "a recording (glassfuse import or a driver): no truth, no scene.yaml";
  }
  return s;
}

std::string dataset_text(const DatasetSummary& s) {
  std::ostringstream o;
  o << folder_head(s.path, "dataset", s.made_by, s.frames);
  if (s.frames.count > 0) o << ", index " << s.first_index << " to " << s.last_index;
  o << "\n";
  if (s.info.has_camera()) {
    o << "camera:    " << s.info.width << "x" << s.info.height << " px, fx " << fixed(s.info.intrinsics.fx, 2) << " fy "
      << fixed(s.info.intrinsics.fy, 2) << " cx " << fixed(s.info.intrinsics.cx, 2) << " cy " << fixed(s.info.intrinsics.cy, 2)
      << " px, depth unit " << s.info.depth_scale * 1000 << " mm\n";
  } else {
    o << "camera:    none (a sonar-only dataset)\n";
  }
  if (!s.info.bag.empty()) {
    o << "bag:       " << s.info.bag.file;
    for (const auto& [name, stream] : {std::pair<const char*, const io::BagStream*>{"depth", &s.info.bag.depth},
                                       {"camera_info", &s.info.bag.camera_info}, {"amplitude", &s.info.bag.amplitude},
                                       {"range", &s.info.bag.range}, {"pose", &s.info.bag.pose}}) {
      if (stream->present()) o << ", " << name << " " << stream->topic << " (frame " << stream->frame_id << ")";
    }
    o << "\n";
  }
  o << "sonar:     " << span_text(s.sonar, "readings") << "\n"
    << "           limits ";
  if (s.info.sonar_limits_known) {
    o << fixed(s.info.sonar_min_range, 2) << " to " << fixed(s.info.sonar_max_range, 2) << " m, field of view "
      << fixed(s.info.sonar_field_of_view, 2) << " rad; ";
  } else {
    o << "not stated (no sonar: section in dataset.yaml); ";
  }
  if (s.sonar_echoes > 0) {
    o << s.sonar_echoes << " echoes " << fixed(s.nearest_echo_m, 3) << " to " << fixed(s.farthest_echo_m, 3) << " m, ";
  } else {
    o << "no echoes, ";
  }
  o << (s.sonar.count - s.sonar_echoes) << " no echo\n"
    << "poses:     " << (s.poses.count ? span_text(s.poses, "poses") : std::string("none (no poses.csv: the pane map is off)")) << "\n"
    << "truth:     ";
  if (s.truth_masks == 0 && !s.truth_table) {
    o << "no ground truth (eval cannot score this dataset)\n";
  } else {
    o << s.truth_masks << " of " << s.frames.count << " frames with a glass mask, " << s.truth_depths << " with a depth";
    o << (s.truth_table ? ", truth.csv (distance and angle per frame)" : "") << "\n";
  }
  o << "scene:     " << (s.scene ? "scene.yaml (occupancy maps can be scored)" : "none") << "\n";
  return o.str();
}

ResultSummary summarize_result(const std::string& dir) {
  const auto rows = io::read_result(dir);
  ResultSummary s;
  s.path = dir;
  std::vector<uint32_t> us;
  std::set<int64_t> runs;
  bool recording = false;
  for (const auto& r : rows) {
    span_add(s.frames, r.stamp_ns);
    s.detections += static_cast<uint64_t>(std::max(r.detections, 0));
    s.frames_with_glass += r.detections > 0 ? 1 : 0;
    s.source_images = s.source_images || !r.source.empty();
    us.push_back(r.processing_us);
    if (r.seq >= 0) {
      recording = true;
      runs.insert(r.run);
    }
  }
  if (!us.empty()) {
    std::sort(us.begin(), us.end());
    s.median_processing_us = us[us.size() / 2];
    s.max_processing_us = us.back();
  }
  s.runs = runs.size();
  const fs::path map = fs::path(dir) / "map.yaml";
  if (fs::is_regular_file(map)) {
    const io::MapFile m = io::read_map_file(map.string());
    s.map = true;
    s.map_panes = m.panes.size();
    for (const auto& p : m.panes) s.map_confirmed += p.confirmed ? 1 : 0;
  }
  s.made_by = recording ? "glassfuse record (the live node's FusedDepth: seq, run and writer columns)"
                        : "glassfuse process (the pipeline offline)";
  return s;
}

std::string result_text(const ResultSummary& s) {
  std::ostringstream o;
  o << folder_head(s.path, "result", s.made_by, s.frames) << "\n"
    << "glass:     " << s.frames_with_glass << " of " << s.frames.count << " frames with a detection, " << s.detections
    << " detections\n"
    << "time:      median " << s.median_processing_us << " us, max " << s.max_processing_us << " us per frame\n";
  if (s.runs > 0) o << "runs:      " << s.runs << (s.runs > 1 ? " (eval refuses more than one; see docs/dataset.md)" : "") << "\n";
  o << "sources:   " << (s.source_images ? "source/ images (1 speckle, 2 map fill)" : "none") << "\n"
    << "map:       ";
  if (s.map) {
    o << "map.yaml, " << s.map_panes << " panes (" << s.map_confirmed << " confirmed)\n";
  } else {
    o << "none\n";
  }
  return o.str();
}

Kind kind_of(const std::string& path) {
  const fs::path p(path);
  if (fs::is_regular_file(p)) {
    return p.filename() == "frames.csv" || p.filename() == "dataset.yaml" ? kind_of(p.parent_path().string()) : Kind::bag;
  }
  if (!fs::is_directory(p)) return Kind::unknown;
  if (fs::is_regular_file(p / "dataset.yaml")) return Kind::dataset;
  if (fs::is_regular_file(p / "frames.csv") && has_fused_header(p / "frames.csv")) return Kind::result;
  if (fs::is_regular_file(p / "metadata.yaml")) return Kind::bag;
  bool storage = false, parent = false;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(p, ec)) {
    const auto ext = entry.path().extension();
    if (entry.is_regular_file() && (ext == ".db3" || ext == ".mcap")) storage = true;
    if (entry.is_directory() && (fs::is_regular_file(entry.path() / "dataset.yaml") ||
                                 fs::is_regular_file(entry.path() / "frames.csv"))) {
      parent = true;
    }
  }
  if (parent) return Kind::parent;
  return storage ? Kind::bag : Kind::unknown;
}

}  // namespace glassfuse::info
