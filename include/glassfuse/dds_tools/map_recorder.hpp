#pragma once
// Ground-station side: subscribes the node's GlassMap (reliable, transient-local: a late start still
// gets the current map) and keeps the newest one as DIR/map.yaml (docs/dataset.md), replaced
// atomically on every message so a crash never leaves half a file.
#include <chrono>
#include <memory>
#include <string>

namespace glassfuse::dds {
class Participant;
}

namespace glassfuse::msg {
class GlassMap;
}

namespace glassfuse::dds_tools {

// The map as YAML: revision, stamp and one entry per pane (id, confirmed, observations, confidence,
// normal, offset, polygon in the world frame).
std::string glass_map_yaml(const msg::GlassMap& map);

class MapRecorder {
 public:
  MapRecorder(dds::Participant& participant, const std::string& topic, const std::string& dir);
  ~MapRecorder();

  size_t received() const;
  bool wait_for(size_t count, std::chrono::milliseconds timeout) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse::dds_tools
