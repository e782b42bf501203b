#pragma once
// map.yaml: the pane map in the world frame, as `record` keeps the node's GlassMap and `process`
// saves its map after the last frame; read back as the prior map of a later flight
// (map.prior_file, docs/map.md "A prior map"). Format: docs/dataset.md.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "glassfuse/io/dataset.hpp"  // DatasetError
#include "glassfuse/map/pane_map.hpp"

namespace glassfuse::io {

struct MapFilePane {
  uint32_t id = 0;
  bool confirmed = false;
  uint32_t observations = 0;
  double confidence = 1;
  int64_t first_seen_ns = 0, last_seen_ns = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // world, unit
  double offset = 0;                                  // normal . X = offset, m
  std::vector<Eigen::Vector3d> polygon;               // world, m
};

// The only frame the node's poses and maps use: a map in any other frame is not ours to draw.
constexpr const char* kMapFrameId = "world";

struct MapFile {
  std::string frame_id = kMapFrameId;
  int64_t stamp_ns = 0;
  uint64_t revision = 0;
  std::vector<MapFilePane> panes;
};

MapFile map_file_of(const PaneMap& map, int64_t stamp_ns);
std::string map_file_text(const MapFile& map);
// Written atomically (whole or absent); throws DatasetError.
void write_map_file(const std::string& path, const MapFile& map);

// Throws DatasetError naming the file (and the line) for a file that is missing, not YAML, not
// `format: glassfuse-map` version 1, in another frame than "world", or whose panes have non-finite
// values, a normal off unit length by more than 1 %, fewer than 3 vertices, vertices further than
// 5 cm off their plane, no area, or a duplicate or zero id.
MapFile read_map_file(const std::string& path);

// The confirmed panes of `map` (tentative ones are left out: too little evidence to draw).
std::vector<PriorPane> prior_panes(const MapFile& map);
// A map.prior_file's confirmed panes: read_map_file, then prior_panes (throws DatasetError).
std::vector<PriorPane> read_prior_panes(const std::string& path);

}  // namespace glassfuse::io
