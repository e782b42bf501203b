#include "glassfuse/io/map_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "glassfuse/io/atomic_file.hpp"
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/yaml_limits.hpp"

namespace glassfuse::io {

namespace {

constexpr double kUnitTolerance = 0.01;   // |normal| may be off 1 by this (the file rounds to 9 digits)
constexpr double kPlaneToleranceM = 0.05;  // a vertex further off its plane is another convention
constexpr double kMinAreaM2 = 1e-6;

Eigen::Vector3d vector3(const YAML::Node& node) {
  const auto v = node.as<std::vector<double>>();
  if (v.size() != 3) throw YAML::RepresentationException(node.Mark(), "expected [x, y, z]");
  return {v[0], v[1], v[2]};
}

// Twice the polygon's area projected along `normal` (vertices in order).
double twice_area(const std::vector<Eigen::Vector3d>& polygon, const Eigen::Vector3d& normal) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < polygon.size(); ++i) sum += polygon[i].cross(polygon[(i + 1) % polygon.size()]);
  return std::abs(sum.dot(normal));
}

}  // namespace

MapFile map_file_of(const PaneMap& map, int64_t stamp_ns) {
  MapFile file;
  file.stamp_ns = stamp_ns;
  file.revision = map.revision();
  for (const MapPane& p : map.panes()) {
    file.panes.push_back({p.id, p.confirmed, p.observations, p.confidence(map.parameters()), p.first_seen_ns,
                          p.last_seen_ns, p.normal, p.offset, p.outline_world()});
  }
  return file;
}

std::string map_file_text(const MapFile& map) {
  std::ostringstream out;
  out.precision(9);
  out << "format: glassfuse-map\nversion: 1\nframe_id: " << map.frame_id << "\nstamp_ns: " << map.stamp_ns
      << "\nrevision: " << map.revision << "\npanes:" << (map.panes.empty() ? " []\n" : "\n");
  for (const auto& p : map.panes) {
    out << "  - id: " << p.id << "\n    confirmed: " << (p.confirmed ? "true" : "false")
        << "\n    observations: " << p.observations << "\n    confidence: " << p.confidence
        << "\n    first_seen_ns: " << p.first_seen_ns << "\n    last_seen_ns: " << p.last_seen_ns << "\n    normal: ["
        << p.normal.x() << ", " << p.normal.y() << ", " << p.normal.z() << "]\n    offset: " << p.offset
        << "\n    polygon:\n";
    for (const auto& x : p.polygon) out << "      - [" << x.x() << ", " << x.y() << ", " << x.z() << "]\n";
  }
  return out.str();
}

void write_map_file(const std::string& path, const MapFile& map) {
  try {
    write_file_atomically(path, map_file_text(map));
  } catch (const std::runtime_error& e) {
    throw DatasetError(e.what());
  }
}

MapFile read_map_file(const std::string& path) {
  auto at = [&](const YAML::Node& node) { return path + ":" + std::to_string(node.Mark().line + 1) + ": "; };
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw DatasetError(path + ": no such file (a map.yaml of glassfuse record or process)");
  if (!std::filesystem::is_regular_file(path, error)) throw DatasetError(path + ": not a regular file");
  YAML::Node root;
  try {
    root = load_yaml_file(path);
  } catch (const YAML::Exception& e) {
    throw DatasetError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  } catch (const std::exception& e) {
    throw DatasetError(path + ": " + e.what());
  }
  if (!root.IsMap() || root["format"].as<std::string>("") != "glassfuse-map" || root["version"].as<int>(0) != 1) {
    throw DatasetError(path + ": not a glassfuse-map version 1 file (the map.yaml of glassfuse record or process)");
  }
  MapFile map;
  map.frame_id = root["frame_id"].as<std::string>("");
  if (map.frame_id != kMapFrameId) {
    throw DatasetError(at(root["frame_id"]) + "frame_id '" + map.frame_id + "' is not '" + kMapFrameId +
                       "', the frame of the node's poses and maps");
  }
  try {
    map.stamp_ns = root["stamp_ns"].as<int64_t>(0);
    map.revision = root["revision"].as<uint64_t>(0);
  } catch (const YAML::Exception& e) {
    throw DatasetError(at(root) + "stamp_ns and revision must be integers: " + e.msg);
  }
  const YAML::Node panes = root["panes"];
  if (!panes || !panes.IsSequence()) throw DatasetError(path + ": missing list 'panes'");
  std::set<uint32_t> ids;
  for (const auto& node : panes) {
    if (!node.IsMap()) throw DatasetError(at(node) + "a pane must be a map");
    MapFilePane p;
    try {
      p.id = node["id"].as<uint32_t>();
      p.confirmed = node["confirmed"].as<bool>();
      p.observations = node["observations"].as<uint32_t>();
      p.confidence = node["confidence"].as<double>(1.0);
      p.first_seen_ns = node["first_seen_ns"].as<int64_t>(0);
      p.last_seen_ns = node["last_seen_ns"].as<int64_t>(0);
      p.normal = vector3(node["normal"]);
      p.offset = node["offset"].as<double>();
      if (!node["polygon"].IsSequence()) throw YAML::RepresentationException(node.Mark(), "polygon must be a list");
      for (const auto& x : node["polygon"]) p.polygon.push_back(vector3(x));
    } catch (const YAML::Exception& e) {
      throw DatasetError(at(node) + "bad pane (needs id, confirmed, observations, normal, offset, polygon): " + e.msg);
    }
    bool finite = p.normal.allFinite() && std::isfinite(p.offset) && std::isfinite(p.confidence);
    for (const auto& x : p.polygon) finite = finite && x.allFinite();
    if (!finite) throw DatasetError(at(node) + "pane " + std::to_string(p.id) + " has a non-finite value");
    if (p.id == 0 || !ids.insert(p.id).second) {
      throw DatasetError(at(node) + "pane id " + std::to_string(p.id) + " is zero or not unique");
    }
    if (std::abs(p.normal.norm() - 1.0) > kUnitTolerance) {
      throw DatasetError(at(node) + "pane " + std::to_string(p.id) + ": normal is not a unit vector");
    }
    if (p.polygon.size() < 3) throw DatasetError(at(node) + "pane " + std::to_string(p.id) + ": fewer than 3 vertices");
    for (size_t i = 0; i < p.polygon.size(); ++i) {
      const double off = std::abs(p.normal.dot(p.polygon[i]) - p.offset);
      if (off > kPlaneToleranceM) {
        std::ostringstream m;
        m << at(node) << "pane " << p.id << ": vertex " << i << " lies " << off
          << " m off the plane normal . X = offset (not this format's convention: world points on the pane)";
        throw DatasetError(m.str());
      }
    }
    if (twice_area(p.polygon, p.normal) < 2 * kMinAreaM2) {
      throw DatasetError(at(node) + "pane " + std::to_string(p.id) + ": the polygon has no area");
    }
    map.panes.push_back(std::move(p));
  }
  return map;
}

std::vector<PriorPane> prior_panes(const MapFile& map) {
  std::vector<PriorPane> out;
  for (const auto& p : map.panes) {
    if (!p.confirmed) continue;
    out.push_back({p.id, p.normal, p.offset, p.polygon, p.observations, p.first_seen_ns, p.last_seen_ns});
  }
  return out;
}

std::vector<PriorPane> read_prior_panes(const std::string& path) { return prior_panes(read_map_file(path)); }

}  // namespace glassfuse::io
