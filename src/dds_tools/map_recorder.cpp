#include "glassfuse/dds_tools/map_recorder.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "GlassMapPubSubTypes.h"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/io/map_file.hpp"

namespace glassfuse::dds_tools {

namespace fs = std::filesystem;

std::string glass_map_yaml(const msg::GlassMap& map) {
  io::MapFile file;
  file.frame_id = map.header().frame_id();
  file.stamp_ns = msg_conversion::to_nanoseconds(map.header().stamp());
  file.revision = map.revision();
  for (const auto& p : map.panes()) {
    io::MapFilePane pane;
    pane.id = p.id();
    pane.confirmed = p.confirmed();
    pane.observations = p.observations();
    pane.confidence = p.confidence();
    pane.first_seen_ns = msg_conversion::to_nanoseconds(p.first_seen());
    pane.last_seen_ns = msg_conversion::to_nanoseconds(p.last_seen());
    pane.normal = {p.normal()[0], p.normal()[1], p.normal()[2]};
    pane.offset = p.offset();
    for (const auto& x : p.polygon()) pane.polygon.emplace_back(x.x(), x.y(), x.z());
    file.panes.push_back(std::move(pane));
  }
  return io::map_file_text(file);  // one writer of the format, which read_map_file reads back
}

struct MapRecorder::Impl {
  Impl(dds::Participant& participant, const std::string& topic, const std::string& dir) : dir(dir) {
    fs::create_directories(dir);
    reader = std::make_unique<dds::Reader<msg::GlassMap, msg::GlassMapPubSubType>>(
        participant, topic, "map_reader", [this](msg::GlassMap&& map) { write(map); });
  }

  // Small (a few kB): written on the listener thread, to a temporary file renamed over map.yaml.
  void write(const msg::GlassMap& map) {
    const fs::path target = fs::path(dir) / "map.yaml";
    const fs::path temporary = fs::path(dir) / "map.yaml.tmp";
    {
      std::ofstream out(temporary);
      out << glass_map_yaml(map);
      if (!out) {
        std::fprintf(stderr, "record: cannot write %s\n", temporary.c_str());
        return;
      }
    }
    std::error_code error;
    fs::rename(temporary, target, error);
    if (error) std::fprintf(stderr, "record: cannot replace %s: %s\n", target.c_str(), error.message().c_str());
    std::lock_guard<std::mutex> lock(mutex);
    ++count;
  }

  std::string dir;
  mutable std::mutex mutex;
  size_t count = 0;
  std::unique_ptr<dds::Reader<msg::GlassMap, msg::GlassMapPubSubType>> reader;
};

MapRecorder::MapRecorder(dds::Participant& participant, const std::string& topic, const std::string& dir)
    : impl_(std::make_unique<Impl>(participant, topic, dir)) {}

MapRecorder::~MapRecorder() { impl_->reader.reset(); }

size_t MapRecorder::received() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->count;
}

bool MapRecorder::wait_for(size_t count, std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (received() < count) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace glassfuse::dds_tools
